"""Checks a main job's RESULTS/index.html in a real headless browser (Debian's chromium):

    check_results_page.py RESULTS [CHROMIUM]

- every link and image source is relative and names a file that exists (no network, no
  broken link), and every table (CSV/JSON) under RESULTS is linked;
- chromium loads the page and the page's own load check reports every figure decoded
  (body data-figures-shown = the number of figures, data-figures-broken = 0);
- a screenshot of the page decodes and is not blank.
Exits non-zero with what failed.
"""
import html.parser
import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib.image


class Links(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.links, self.figures, self.body = [], 0, {}

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        for key in ("href", "src"):
            if key in attrs:
                self.links.append(attrs[key])
        if tag == "img" and "figure" in (attrs.get("class") or ""):
            self.figures += 1
        if tag == "body":
            self.body = attrs


def parse(text):
    parser = Links()
    parser.feed(text)
    return parser


def main():
    results = sys.argv[1]
    chromium = sys.argv[2] if len(sys.argv) > 2 else shutil.which("chromium")
    failures = []
    page = os.path.join(results, "index.html")
    source = parse(open(page).read())
    for link in source.links:
        if "://" in link or link.startswith(("/", "//")):
            failures.append(f"link {link} is not relative")
        elif not os.path.exists(os.path.join(results, link)):
            failures.append(f"broken link {link}")
    pngs = sorted(f for f in os.listdir(results) if f.endswith(".png"))
    if source.figures != len(pngs) or not pngs:
        failures.append(f"{source.figures} figures on the page, {len(pngs)} PNGs in {results}")
    for folder, subfolders, files in os.walk(results):
        subfolders[:] = [d for d in subfolders if not d.startswith(".")]
        for name in files:
            path = os.path.relpath(os.path.join(folder, name), results)
            if name.endswith((".csv", ".json")) and path not in source.links:
                failures.append(f"table {path} is not linked")
    if not chromium or not os.access(chromium, os.X_OK):
        failures.append("no chromium (cmake/install-deps.sh installs Debian's)")
    else:
        # The browser is not ours: the sanitizer build's LD_PRELOAD of the ASan runtime (for
        # processes that load the instrumented plugin) is not passed to it.
        environment = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
        with tempfile.TemporaryDirectory() as profile:
            common = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                      f"--user-data-dir={profile}", "--virtual-time-budget=10000", "--window-size=1400,3000"]
            url = "file://" + os.path.abspath(page)
            dom = subprocess.run(common + ["--dump-dom", url], capture_output=True, text=True, timeout=120,
                                 env=environment)
            loaded = parse(dom.stdout)
            shown = loaded.body.get("data-figures-shown")
            broken = loaded.body.get("data-figures-broken")
            print(f"results page in chromium: {shown} figures shown, {broken} broken, {len(source.links)} links")
            if shown != str(len(pngs)) or broken != "0":
                failures.append(f"chromium: figures shown {shown}, broken {broken} (stderr: {dom.stderr[-400:]})")
            shot = os.path.join(profile, "page.png")
            subprocess.run(common + [f"--screenshot={shot}", url], capture_output=True, timeout=120, env=environment)
            if not os.path.exists(shot):
                failures.append("chromium wrote no screenshot")
            else:
                image = matplotlib.image.imread(shot)
                if image.shape[0] < 500 or image.std() == 0:
                    failures.append(f"the screenshot is blank or small: {image.shape}")
    for failure in failures:
        print("FAIL:", failure)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
