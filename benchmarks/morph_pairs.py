#!/usr/bin/env python3
"""Morphs between genus-0 pairs of CGAL's data set, seamless against seamed.

For every pair with a landmark file in benchmarks/landmarks/ (written by
make_landmarks.py: head, tail, feet, or head, hands and feet), `cutfold
morph` runs in the same run with

  - seamless, the file's landmarks (the default: consistent cuts, then B's
    drawing optimized against A's metric);
  - the same with --composed-iterations 0 (the maps before that optimization);
  - seamless, the file's first 4 landmarks;
  - seamless, no landmarks (the automatic set);
  - seamed (--seams independent) with the file's landmarks (they then only
    align), the paper's method of §5;

and the report's figures are collected: the composed map's L2 stretch and
symmetric Dirichlet energy (B scaled to A's area), the landmark error, the
open edges per frame, the middle frame's self-intersections, wall time and
peak memory of the command. Writes benchmarks/results/morph_pairs.csv and
docs/morph_benchmark.md (the tables docs/morph.md cites).

    python3 benchmarks/morph_pairs.py [--build build]
"""
import argparse, csv, json, os, statistics, subprocess, sys, tempfile, time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build"))
a = ap.parse_args()
data = os.path.join(a.build, "cgal-data", "data", "meshes")
exe = os.path.join(a.build, "cutfold")
lm_dir = os.path.join(root, "benchmarks", "landmarks")


def run(args):
    """Runs the command; returns (exit code, wall seconds, peak KB)."""
    t0 = time.monotonic()
    p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(p.pid, 0)
    return os.waitstatus_to_exitcode(status), time.monotonic() - t0, usage.ru_maxrss


rows = []
pairs = sorted(f[:-4] for f in os.listdir(lm_dir) if f.endswith(".txt"))
with tempfile.TemporaryDirectory() as tmp:
    for name in pairs:
        mesh_a, mesh_b = name.split("-")
        pairs_file = os.path.join(lm_dir, name + ".txt")
        with open(pairs_file) as f:
            lines = [l for l in f if l.split("#")[0].strip()]
        four = os.path.join(tmp, name + "-4.txt")
        with open(four, "w") as f:
            f.writelines(lines[:4])
        for mode, extra in (("seamless, file", ["--landmarks", pairs_file]),
                            ("seamless, file, not optimized", ["--landmarks", pairs_file, "--composed-iterations", "0"]),
                            ("seamless, 4", ["--landmarks", four]),
                            ("seamless, automatic", []),
                            ("seamed", ["--landmarks", pairs_file, "--seams", "independent"])):
            out = os.path.join(tmp, name + "-" + mode.replace(", ", "-"))
            code, wall, kb = run([exe, "morph", os.path.join(data, mesh_a + ".off"), os.path.join(data, mesh_b + ".off"),
                                  "--frames", "5", "--picture-size", "64", "--out", out] + extra)
            row = {"pair": name, "mode": mode, "exit": code, "seconds": round(wall, 2), "peak_mb": round(kb / 1024)}
            if code == 0:
                j = json.load(open(os.path.join(out, name + ".morph.json")))
                row.update({
                    "landmarks": len(j["landmarks"]["pairs"]),
                    "seamless": j["seams"]["seamless"],
                    "open_edges": j["seams"]["open_edges_per_frame"],
                    "l2": j["composed_map"]["l2_stretch"],
                    "dirichlet": j["composed_map"]["symmetric_dirichlet"],
                    "landmark_error": j["landmarks"]["error_over_diagonal_of_b"],
                    "self_intersections": j["seams"]["middle_frame_self_intersecting_face_pairs"],
                    "refinement_triangles": j["refinement"]["triangles"],
                    "holds": j["correspondence"]["holds"],
                })
            rows.append(row)
            print(row, file=sys.stderr)

os.makedirs(os.path.join(root, "benchmarks", "results"), exist_ok=True)
keys = ["pair", "mode", "exit", "landmarks", "seamless", "open_edges", "l2", "dirichlet", "landmark_error",
        "self_intersections", "refinement_triangles", "holds", "seconds", "peak_mb"]
with open(os.path.join(root, "benchmarks", "results", "morph_pairs.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, keys)
    w.writeheader()
    for r in rows:
        w.writerow({k: r.get(k, "") for k in keys})


def fmt(x, digits=3):
    if isinstance(x, float):
        return f"{x:.{digits}g}"
    return "" if x is None else str(x)


md = ["# Morph benchmark: seamless against seamed", "",
      "Written by `benchmarks/morph_pairs.py` (do not edit by hand). Every pair of CGAL's data set with a landmark "
      "file in `benchmarks/landmarks/`, each mode run by `cutfold morph` in the same run (5 frames). L2 and "
      "Dirichlet: the composed map A → B on the common refinement, B scaled to A's area; landmark error: over B's "
      "bounding-box diagonal; open edges: per frame; self-intersections: face pairs of the middle frame "
      "(information; counted up to 400k triangles).", "",
      "| pair | mode | landmarks | seamless | open edges | L2 | sym. Dirichlet | landmark error | self-intersections | s | MB |",
      "|---|---|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    if r["exit"] != 0:
        md.append(f"| {r['pair']} | {r['mode']} | exit {r['exit']} | | | | | | | {r['seconds']} | {r['peak_mb']} |")
        continue
    md.append(f"| {r['pair']} | {r['mode']} | {r['landmarks']} | {'yes' if r['seamless'] else 'no'} | {r['open_edges']} | "
              f"{fmt(r['l2'])} | {fmt(r['dirichlet'])} | {fmt(r['landmark_error'], 2)} | {fmt(r['self_intersections'])} | "
              f"{r['seconds']} | {r['peak_mb']} |")
md.append("")


def med(mode, key):
    v = [r[key] for r in rows if r["mode"] == mode and r["exit"] == 0 and isinstance(r.get(key), (int, float))]
    return statistics.median(v) if v else None


md.append("Medians over the pairs:")
md.append("")
md.append("| mode | L2 | landmark error | open edges | seconds | peak MB |")
md.append("|---|---|---|---|---|---|")
for mode in ("seamless, file", "seamless, file, not optimized", "seamless, 4", "seamless, automatic", "seamed"):
    md.append(f"| {mode} | {fmt(med(mode, 'l2'))} | {fmt(med(mode, 'landmark_error'), 2)} | {fmt(med(mode, 'open_edges'))} | "
              f"{fmt(med(mode, 'seconds'))} | {fmt(med(mode, 'peak_mb'))} |")
ok = sum(1 for r in rows if r["mode"].startswith("seamless") and r["exit"] == 0 and r.get("seamless") and
         r.get("open_edges") == 0 and r.get("landmark_error") == 0 and r.get("holds"))
total = sum(1 for r in rows if r["mode"].startswith("seamless"))
md.append("")
by = {(r["pair"], r["mode"]): r for r in rows if r["exit"] == 0}
ratios = [(by[(p, "seamless, file")]["l2"] / by[(p, "seamless, file, not optimized")]["l2"],
           by[(p, "seamless, file")]["seconds"] / by[(p, "seamless, file, not optimized")]["seconds"], p)
          for p in pairs if (p, "seamless, file") in by and (p, "seamless, file, not optimized") in by]
if ratios:
    md.append("B's drawing optimized against A's metric, against the same maps before it (the file's landmarks): "
              f"composed L2 ratio median {fmt(statistics.median(r[0] for r in ratios))} "
              f"(from {fmt(min(r[0] for r in ratios))} to {fmt(max(r[0] for r in ratios))}), lower on "
              f"{sum(1 for r in ratios if r[0] < 1)} of {len(ratios)} pairs; time ratio median "
              f"{fmt(statistics.median(r[1] for r in ratios))}.")
    md.append("")
md.append(f"Seamless runs with 0 open edges, exact landmarks and a verified correspondence: {ok} of {total}.")
md.append("")
with open(os.path.join(root, "docs", "morph_benchmark.md"), "w") as f:
    f.write("\n".join(md))
print("\n".join(md))
