#!/usr/bin/env python3
"""Checks that every include points down the pipeline.

The stages and what each may use come from cmake/layers.txt (the one table;
CMakeLists.txt links a probe per stage from it as well). A file of one stage
may include the headers of its own stage and of the stages it may use,
directly or transitively, never others. No file anywhere (library, tests,
benchmarks, examples) includes another folder's private header with a
relative "../" path into src/; tests, benchmarks, examples and peers include the
library's headers as "cutfold/..." only. Run by the test suite
(Layers.IncludesPointDownThePipeline); exit status 1 lists the offences.
"""
import pathlib
import re
import sys


def read_layers(root: pathlib.Path) -> dict:
    may = {}
    for n, line in enumerate((root / "cmake" / "layers.txt").read_text().splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        name, _, deps = line.partition(":")
        may[name.strip()] = deps.split()
    for name, deps in may.items():
        for d in deps:
            if d not in may:
                raise SystemExit(f"cmake/layers.txt: {name} may use {d}, which is not a stage")
    return may


def closure(may: dict) -> dict:
    out = {}

    def reach(name, seen):
        for d in may[name]:
            if d not in seen:
                seen.add(d)
                reach(d, seen)
        return seen

    for name in may:
        out[name] = reach(name, set())
        if name in out[name]:
            raise SystemExit(f"cmake/layers.txt: {name} may use itself through a cycle")
    return out


def stage_of(path: pathlib.Path, root: pathlib.Path) -> str:
    rel = path.relative_to(root).parts
    if rel[0] == "include":
        rel = rel[2:]  # include/cutfold/...
    else:
        rel = rel[1:]  # src/...
    if len(rel) == 1:
        return pathlib.Path(rel[0]).stem  # error.hpp, pipeline.cpp
    return rel[0]


INCLUDE = re.compile(r'\s*#\s*include\s+"([^"]+)"')


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    may = read_layers(root)
    allowed = closure(may)
    bad = []
    library = list((root / "include" / "cutfold").rglob("*.hpp")) + list((root / "src").rglob("*.[ch]pp"))
    for f in library:
        me = stage_of(f, root)
        if me not in may:
            bad.append(f"{f.relative_to(root)}: stage '{me}' is not in cmake/layers.txt")
            continue
        for n, line in enumerate(f.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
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
            if other not in may:
                bad.append(f"{where}: includes {target}, whose stage is not in cmake/layers.txt")
            elif other != me and other not in allowed[me]:
                bad.append(f"{where}: {me} includes {target}, from {other}, which cmake/layers.txt does not let it use")
    outside = [p for d in ("tests", "benchmarks", "examples", "peers") for p in (root / d).rglob("*.[ch]pp")]
    for f in outside:
        for n, line in enumerate(f.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if m and ("src/" in m.group(1) or m.group(1).startswith("../../")):
                bad.append(f"{f.relative_to(root)}:{n}: reaches into the library's sources: {m.group(1)}")
    for b in bad:
        print(b)
    print(f"{len(library) + len(outside)} files checked, {len(bad)} includes point up the pipeline or into src/")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
