"""Every relative link of the README and the docs/ pages leads somewhere: the file (or folder)
exists, and a #fragment names a heading of the target page, by GitHub's rule for heading
anchors (lower case; punctuation but hyphens and underscores dropped; blanks become
hyphens). Exits 1 naming every broken link with its page and line."""
import os
import re
import sys

root = sys.argv[1]
pages = [os.path.join(root, "README.md")] + sorted(
    os.path.join(root, "docs", name) for name in os.listdir(os.path.join(root, "docs")) if name.endswith(".md"))


def anchors(path):
    found, in_code = set(), False
    for line in open(path, encoding="utf-8"):
        if line.startswith("```"):
            in_code = not in_code
        m = re.match(r"^#{1,6} (.*)", line)
        if m and not in_code:
            text = m.group(1).strip().lower()
            found.add(re.sub(r"[^\w\- ]", "", text).replace(" ", "-"))
    return found


broken, checked = [], 0
for page in pages:
    in_code = False
    for number, line in enumerate(open(page, encoding="utf-8"), 1):
        if line.startswith("```"):
            in_code = not in_code
        if in_code:
            continue
        for target in re.findall(r"\]\(([^)\s]+)\)", line):
            if re.match(r"^[a-z]+:", target):
                continue
            checked += 1
            path, _, fragment = target.partition("#")
            resolved = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
            where = f"{os.path.relpath(page, root)}:{number}: {target}"
            if not os.path.exists(resolved):
                broken.append(f"{where}: no {os.path.relpath(resolved, root)}")
            elif fragment and resolved.endswith(".md") and fragment not in anchors(resolved):
                broken.append(f"{where}: no heading #{fragment} in {os.path.relpath(resolved, root)}")
for line in broken:
    print(line)
print(f"{len(pages)} pages, {checked} relative links, {len(broken)} broken")
sys.exit(1 if broken else 0)
