#!/usr/bin/env python3
"""The concept folders read top-down as the data flows: a header or source in one folder
includes only its own folder and those above it (docs/development.md, Folders). Exits 1 naming every
include that climbs back up, or a folder the order does not know."""
import glob
import os
import re
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
# Folders on one level may not include each other: structure, nonaffine and mechanics all
# read contacts, none reads another; in the analyzer, mechanics (the elastic moduli, from the
# Hessian and its factorisations) and cycle (the main job's tables) both read vibrations.
core = {"dump": 0, "geometry": 1, "contacts": 2, "structure": 3, "nonaffine": 3, "mechanics": 3, "cycle": 4}
analyzer = {"parallel": 0, "io": 1, "structure": 2, "vibrations": 3, "mechanics": 4, "cycle": 4, "cli": 5}
problems = []


scanned = 0


def check(pattern, levels, prefix):
    global scanned
    for path in glob.glob(os.path.join(root, pattern)):
        scanned += 1
        here = os.path.basename(os.path.dirname(path))
        if here not in levels:
            problems.append(f"{path}: folder '{here}' has no place in the order")
            continue
        for there in re.findall(r'#include "jamvib/' + prefix + r'/(\w+)/', open(path, encoding="utf-8").read()):
            if there not in levels:
                problems.append(f"{path}: includes unknown folder '{there}'")
            elif levels[there] > levels[here] or (levels[there] == levels[here] and there != here):
                problems.append(f"{path}: {here}/ includes {there}/, which comes later in the data flow")


check("core/include/jamvib/core/*/*.hpp", core, "core")
for pattern in ("analyzer/include/jamvib/analyzer/*/*.hpp", "analyzer/src/*/*.cpp", "analyzer/src/*/*.hpp"):
    check(pattern, analyzer, "analyzer")
# The Python bindings sit above the library, beside the CLI: they include the library's
# headers, never the CLI's (the command line is not a library).
for path in glob.glob(os.path.join(root, "python", "src", "*.[ch]pp")):
    scanned += 1
    text = open(path, encoding="utf-8").read()
    for there in re.findall(r'#include "jamvib/analyzer/(\w+)/', text):
        if there not in analyzer or there == "cli":
            problems.append(f"{path}: includes unknown folder '{there}'")
    if re.search(r'#include "[^"]*(cli/|subcommands\.hpp|analyzer/src/)', text):
        problems.append(f"{path}: the Python bindings include the CLI's sources; call the library instead")
if scanned < 50:
    problems.append(f"only {scanned} files found under {root}: is it the project's root?")
for problem in problems:
    print(problem)
sys.exit(1 if problems else 0)
