#!/usr/bin/env python3
"""Checks the include direction of the code base (docs/developing.md, "Layout and dependencies").

- Upwards only: base/ <- dem/, fem/ <- coupling/ <- app/. dem/ and fem/ never include each other,
  nor coupling/ or app/; dem/ includes no deal.II header; coupling/ (the DEM-FEM exchange)
  includes nothing of app/ (the program).
- Inside dem/ and app/, each sub-folder includes only the sub-folders below it in LAYERS and
  APP_LAYERS (so there is no cycle).
- Every project include names a file that exists (a stale path after a move fails here, not in a
  later build of somebody else).
Exits 1 with one line per violation.
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# sub-folder of dem/ -> the sub-folders it may include (besides itself)
LAYERS = {
    "particles": set(),
    "contact": set(),
    "walls": {"contact", "particles"},
    "neighbors": {"contact", "particles"},
    "heat": {"contact", "particles", "walls"},
    "clumps": {"particles"},
    "shapes": {"clumps", "particles", "walls", "contact"},
    "parallel": {"contact", "particles", "walls", "neighbors", "heat"},
    "engine": {"contact", "particles", "walls", "neighbors", "heat", "clumps", "parallel"},
    "io": {"contact", "particles", "walls", "neighbors", "heat", "engine", "clumps", "shapes",
           "parallel"},
    "analysis": {"particles", "clumps"},
}
# sub-folder of app/ -> the sub-folders it may include (besides itself)
APP_LAYERS = {
    "scene": set(),
    "plots": set(),
    "analysis": {"scene", "plots"},
    "substrate": {"scene"},
    "output": {"scene", "substrate"},
    "build": {"scene", "output", "substrate"},
    "run": {"scene", "analysis", "substrate", "output", "build"},
    "sweep": {"scene"},
    "cli": {"scene", "plots", "analysis", "substrate", "output", "run", "sweep", "build"},
}
GENERATED = {  # written by dem/CMakeLists.txt and app/CMakeLists.txt
    "dem/contact/model_headers.hpp",
    "app/plots/plot_layer_script.hpp",
    "app/plots/sweep_plot_script.hpp",
    "app/plots/plot_run_script.hpp",
}
TOPS = ("base", "dem", "fem", "coupling", "app")

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)


def sources(top):
    for base, _, files in os.walk(os.path.join(ROOT, top)):
        for f in files:
            if f.endswith((".hpp", ".cpp", ".cc", ".h")):
                yield os.path.relpath(os.path.join(base, f), ROOT)


def main():
    bad = []
    for top in TOPS:
        for path in sources(top):
            text = open(os.path.join(ROOT, path), encoding="utf-8").read()
            parts = path.split(os.sep)
            for inc in INCLUDE.findall(text):
                head = inc.split("/")[0]
                if head in TOPS:
                    if inc not in GENERATED and not os.path.exists(os.path.join(ROOT, inc)):
                        bad.append(f"{path}: includes {inc}, which does not exist")
                if top == "base" and head in ("dem", "fem", "coupling", "app"):
                    bad.append(f"{path}: base/ includes {inc}")
                if top == "dem" and (head in ("fem", "coupling", "app") or inc.startswith("deal.II/")):
                    bad.append(f"{path}: dem/ includes {inc}")
                if top == "fem" and head in ("dem", "coupling", "app"):
                    bad.append(f"{path}: fem/ includes {inc}")
                if top == "coupling" and head == "app":
                    bad.append(f"{path}: coupling/ includes {inc}")
                if top == "app" and head == "app":
                    mine = parts[1] if len(parts) > 2 else None
                    theirs = inc.split("/")[1]
                    if mine is None or mine not in APP_LAYERS:
                        bad.append(f"{path}: an app/ source outside the known sub-folders")
                    elif theirs not in APP_LAYERS:
                        bad.append(f"{path}: includes {inc} of no known app/ sub-folder")
                    elif theirs != mine and theirs not in APP_LAYERS[mine]:
                        bad.append(f"{path}: app/{mine} may not include app/{theirs} ({inc})")
                if top == "dem" and head == "dem":
                    mine = parts[1] if len(parts) > 2 else None
                    if mine is None:
                        bad.append(f"{path}: a dem/ source outside the sub-folders")
                        continue
                    theirs = inc.split("/")[1]
                    if theirs not in LAYERS:
                        bad.append(f"{path}: includes {inc} of no known dem/ sub-folder")
                    elif theirs != mine and theirs not in LAYERS.get(mine, set()):
                        bad.append(f"{path}: dem/{mine} may not include dem/{theirs} ({inc})")
    for line in bad:
        print(line)
    print(f"{len(bad)} include-direction violations")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
