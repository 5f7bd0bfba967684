#!/usr/bin/env python3
"""Checks that every include points down the pipeline.

Stages, lowest first. A file of one stage may include the public headers of
its own stage and of stages below it, never above; no file includes another
folder's private headers (a relative "../" include). Run by the test suite
(Layers.IncludesPointDownThePipeline); exit status 1 lists the offences.
"""
import pathlib
import re
import sys

LAYERS = ["error", "exact", "core", "mesh", "topology", "cut", "graph", "boundary", "quality",
          "draw", "augment", "certify", "locate", "overlay", "render", "io", "pipeline", "texture", "patch", "morph", "cutfold", "api", "python", "cli"]
RANK = {name: i for i, name in enumerate(LAYERS)}


def stage_of(path: pathlib.Path, root: pathlib.Path) -> str:
    rel = path.relative_to(root).parts
    if rel[0] == "include":
        rel = rel[2:]  # include/cutfold/...
    else:
        rel = rel[1:]  # src/...
    if len(rel) == 1:
        return pathlib.Path(rel[0]).stem  # error.hpp, pipeline.cpp
    return rel[0]


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    bad = []
    files = list((root / "include" / "cutfold").rglob("*.hpp")) + list((root / "src").rglob("*.[ch]pp"))
    for f in files:
        me = stage_of(f, root)
        if me not in RANK:
            bad.append(f"{f.relative_to(root)}: stage '{me}' is not in the layer list")
            continue
        for n, line in enumerate(f.read_text().splitlines(), 1):
            m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
            if not m:
                continue
            target = m.group(1)
            where = f"{f.relative_to(root)}:{n}"
            if target.startswith("../"):
                bad.append(f"{where}: includes another folder's private header {target}")
                continue
            t = re.match(r"cutfold/([^/]+)(/|\.hpp$)", target)
            if not t:
                continue  # a header of the same folder
            other = t.group(1)
            if other.endswith(".hpp"):
                other = other[:-4]
            if other not in RANK:
                bad.append(f"{where}: includes {target}, whose stage is not in the layer list")
            elif RANK[other] > RANK[me]:
                bad.append(f"{where}: {me} includes {target} from the later stage {other}")
    for b in bad:
        print(b)
    print(f"{len(files)} files checked, {len(bad)} includes point up the pipeline")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
