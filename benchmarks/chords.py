#!/usr/bin/env python3
"""Does the map sit on the user's own mesh? Chords over CGAL's data set.

For every closed and open mesh of tests/data/cgal_meshes.txt, `cutfold
texture` runs twice in the same run, with the defaults otherwise:

  corners  --chords corners (the default): the square's corners chosen so
           that no chord lies along a side, chords split only where no such
           corners exist;
  split    --chords split: every chord split (the paper's Figure 7).

Collected from each certificate: the chords found and split, whether the
map is on the input mesh (no new surface point), L2 stretch, starved
faces, and the command's wall time. Writes benchmarks/results/chords.csv and
docs/chords_benchmark.md.

    python3 benchmarks/chords.py [--build build] [--timeout 300]
"""
import argparse, csv, json, os, statistics, subprocess, tempfile, time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--timeout", type=float, default=300)
a = ap.parse_args()
data = os.path.join(a.build, "cgal-data", "data", "meshes")
exe = os.path.join(a.build, "cutfold")
entries = []
for line in open(os.path.join(root, "tests", "data", "cgal_meshes.txt")):
    p = line.split()
    if len(p) == 3 and p[0] in ("closed", "open"):
        entries.append((p[0], p[1]))

rows = []
with tempfile.TemporaryDirectory() as tmp:
    for family, mesh in entries:
        for mode in ("corners", "split"):
            out = os.path.join(tmp, mode)
            t0 = time.monotonic()
            try:
                code = subprocess.run([exe, "texture", os.path.join(data, mesh), "--out", out, "--chords", mode,
                                       "--picture-size", "64"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                      timeout=a.timeout).returncode
            except subprocess.TimeoutExpired:
                code = "timeout"
            row = {"family": family, "mesh": mesh, "mode": mode, "exit": code, "seconds": round(time.monotonic() - t0, 2)}
            cert = os.path.join(out, os.path.splitext(mesh)[0] + ".certificate.json")
            if code == 0 and os.path.exists(cert):
                j = json.load(open(cert))
                row.update({"chords": j["chords"]["found"], "split": j["chords"]["split"],
                            "on_input_mesh": j["chords"]["on_input_mesh"], "why_split": j["chords"]["why_split"] or "",
                            "l2": j["quality"]["l2_stretch"], "starved": j["quality"]["starved_faces"],
                            "bijective": j["bijective"]})
            rows.append(row)
            print(row, flush=True)

keys = ["family", "mesh", "mode", "exit", "chords", "split", "on_input_mesh", "why_split", "l2", "starved", "bijective",
        "seconds"]
os.makedirs(os.path.join(root, "benchmarks", "results"), exist_ok=True)
with open(os.path.join(root, "benchmarks", "results", "chords.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, keys)
    w.writeheader()
    for r in rows:
        w.writerow({k: r.get(k, "") for k in keys})

ok = [r for r in rows if r["exit"] == 0]
def of(mode):
    return [r for r in ok if r["mode"] == mode]
def med(mode, key):
    v = [r[key] for r in of(mode) if isinstance(r.get(key), (int, float)) and r[key] is not None]
    return statistics.median(v) if v else None
with_chords = sorted({r["mesh"] for r in of("split") if r.get("chords", 0) > 0})
on_mesh = {m: [r for r in of(m) if r.get("on_input_mesh")] for m in ("corners", "split")}
md = ["# Chords: the map on the user's own mesh", "",
      "Written by `benchmarks/chords.py` (do not edit by hand): `cutfold texture` on every closed and open mesh of "
      "CGAL's data set listed in `tests/data/cgal_meshes.txt`, with `--chords corners` (the default) and "
      "`--chords split` (the paper's Figure 7) in the same run.", "",
      f"Meshes mapped: {len(of('corners'))} (corners), {len(of('split'))} (split). Meshes whose disc has chords: "
      f"{len(with_chords)}.", "",
      "| mode | maps on the input mesh | median L2 | median L2 where chords exist | maps with starved faces |",
      "|---|---|---|---|---|"]
for mode in ("corners", "split"):
    l2c = [r["l2"] for r in of(mode) if r["mesh"] in with_chords and isinstance(r.get("l2"), (int, float))]
    md.append(f"| {mode} | {len(on_mesh[mode])} of {len(of(mode))} | {med(mode, 'l2'):.3g} | "
              f"{statistics.median(l2c) if l2c else float('nan'):.3g} | "
              f"{sum(1 for r in of(mode) if r.get('starved', 0) > 0)} |")
def reason(why):
    if "which no cut moves" in why:
        return "impossible: more than four faces with two edges on the surface's own boundary, each an ear"
    if "against" in why and "with the chords split" in why:
        return "the cut moved off its ears maps with over 5% more L2 stretch than splitting"
    if "times a quarter of the boundary" in why:
        return "four corners would do, but with a side over 1.5 times a quarter of the boundary"
    if "longer arcs" in why:
        return "more than four corners still needed after the moves, for chords cutting off longer arcs (CAD meshes with long thin faces)"
    return "ears left that no move within 10% more seam takes away (a coarse mesh)"
split_rows = [r for r in of("corners") if r.get("split", 0) > 0]
tally = {}
for r in split_rows:
    tally.setdefault(reason(r["why_split"]), []).append(r["mesh"])
md += ["", f"The {len(split_rows)} meshes whose chords are still split, by reason:", "", "| reason | meshes |", "|---|---|"]
for k, v in sorted(tally.items(), key=lambda kv: -len(kv[1])):
    md.append(f"| {k} | {', '.join(v)} |")
md += ["", "Where the corners could not leave the chords alone (the chords are split, and the report says why):", "",
       "| mesh | chords | why |", "|---|---|---|"]
for r in of("corners"):
    if r.get("split", 0) > 0:
        md.append(f"| {r['mesh']} | {r['chords']} | {r['why_split']} |")
md += ["", "Per mesh with chords (L2, corners against split):", "", "| mesh | chords | L2 corners | L2 split |",
       "|---|---|---|---|"]
by = {(r["mesh"], r["mode"]): r for r in ok}
for m in with_chords:
    c, s = by.get((m, "corners"), {}), by.get((m, "split"), {})
    md.append(f"| {m} | {s.get('chords', '')} | {c.get('l2', float('nan')):.4g} | {s.get('l2', float('nan')):.4g} |")
md.append("")
with open(os.path.join(root, "docs", "chords_benchmark.md"), "w") as f:
    f.write("\n".join(md))
# The count quoted in README.md and docs/cli.md, between markers.
import re
count = f"{len(on_mesh['corners'])} of {len(of('corners'))}"
for doc in ("README.md", os.path.join("docs", "cli.md")):
    path = os.path.join(root, doc)
    text = open(path).read()
    text = re.sub(r"<!-- chords:on-mesh -->.*?<!-- /chords -->", f"<!-- chords:on-mesh -->{count}<!-- /chords -->", text)
    open(path, "w").write(text)
print("\n".join(md))
