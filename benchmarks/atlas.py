#!/usr/bin/env python3
"""Atlases against one disc, over CGAL's closed and open meshes.

For every closed and open mesh of tests/data/cgal_meshes.txt, in the same run:

  disc   `cutfold texture FILE` (the default: one disc onto the square);
  atlas  `cutfold texture FILE --charts auto` (charts of L2 <= 1.1 each,
         packed with a gutter of 2 texels at 1024).

Collected from each certificate: L2 stretch of the whole map, the worst
chart's, charts, seam length over sqrt(area), coverage of the square, the
exact verdicts (doubles, gutter, float32), and the command's wall time.
Then the Pareto front for a few meshes: --charts N for N = 2 .. 64, L2
against seam length, plotted. Writes benchmarks/results/atlas.csv,
docs/atlas_benchmark.md and docs/atlas_pareto.svg.

A run whose first round takes under --repeat-below seconds is run
--repeats times in all and its quickest round kept (both the disc and the
atlas): at a few tenths of a second a round's time is mostly the machine's
noise.

    python3 benchmarks/atlas.py [--build build] [--timeout 600] [--repeats 3] [--repeat-below 2] [--only NAME ...]
"""
import argparse, csv, json, os, statistics, subprocess, sys, tempfile, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plots import svg_plot

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--timeout", type=float, default=600)
ap.add_argument("--only", nargs="*", default=None)
ap.add_argument("--repeats", type=int, default=3)
ap.add_argument("--repeat-below", type=float, default=2.0)
a = ap.parse_args()
data = os.path.join(a.build, "cgal-data", "data", "meshes")
exe = os.path.join(a.build, "cutfold")
meshes = []
for line in open(os.path.join(root, "tests", "data", "cgal_meshes.txt")):
    p = line.split()
    if len(p) == 3 and p[0] in ("closed", "open") and (a.only is None or os.path.splitext(p[1])[0] in a.only):
        meshes.append((p[0], p[1]))


def run(mesh, out, extra):
    t0 = time.monotonic()
    try:
        code = subprocess.run([exe, "texture", os.path.join(data, mesh), "--out", out, "--picture-size", "64"] + extra,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=a.timeout).returncode
    except subprocess.TimeoutExpired:
        code = "timeout"
    seconds = round(time.monotonic() - t0, 2)
    cert = os.path.join(out, os.path.splitext(mesh)[0] + ".certificate.json")
    j = json.load(open(cert)) if os.path.exists(cert) else None
    return code, seconds, j


def quickest(mesh, out, extra):
    """run, again while the first round is quick: the quickest round's time (the result is the same every round)."""
    code, seconds, j = run(mesh, out, extra)
    if code == 0 and seconds < a.repeat_below:
        for _ in range(a.repeats - 1):
            seconds = min(seconds, run(mesh, out, extra)[1])
    return code, seconds, j


rows = []
with tempfile.TemporaryDirectory() as tmp:
    for family, mesh in meshes:
        code_d, sec_d, jd = quickest(mesh, os.path.join(tmp, "disc"), [])
        code_a, sec_a, ja = quickest(mesh, os.path.join(tmp, "atlas"), ["--charts", "auto"])
        row = {"family": family, "mesh": mesh, "disc_exit": code_d, "atlas_exit": code_a, "disc_seconds": sec_d, "atlas_seconds": sec_a,
               "time_ratio": round(sec_a / sec_d, 2) if sec_d > 0 else ""}
        if code_d == 0 and jd:
            row.update({"disc_l2": jd["quality"]["l2_stretch"],
                        "disc_seam": round(jd["cut"]["length_over_sqrt_area"], 3) if "cut" in jd else ""})
        if ja and "atlas" in ja:
            at = ja["atlas"]
            row.update({"certified": at["certified"], "charts": at["charts"], "atlas_l2": ja["quality"]["l2_stretch"],
                        "worst_chart_l2": at["worst_chart_l2_stretch"], "seam": round(at["seam_length_over_sqrt_area"], 3),
                        "coverage": round(at["coverage"], 4), "gutter_held": ja["gutter"]["held"],
                        "float32": ja["float32"]["injective"], "starved": ja["quality"]["starved_faces"]})
        rows.append(row)
        print(row, flush=True)

    pareto_meshes = [m for m in ("elephant.off", "bunny00.off", "cheese.off", "elk.off") if m in [x[1] for x in meshes]]
    pareto = {}
    for mesh in pareto_meshes:
        pts = []
        for n in (2, 4, 8, 16, 32, 64):
            code, sec, j = run(mesh, os.path.join(tmp, "pareto"), ["--charts", str(n)])
            if code == 0 and j:
                pts.append((n, j["atlas"]["charts"], j["atlas"]["seam_length_over_sqrt_area"], j["quality"]["l2_stretch"]))
                print(mesh, pts[-1], flush=True)
        pareto[mesh] = pts

keys = ["family", "mesh", "disc_exit", "atlas_exit", "certified", "charts", "disc_l2", "atlas_l2", "worst_chart_l2", "disc_seam",
        "seam", "coverage", "gutter_held", "float32", "starved", "disc_seconds", "atlas_seconds", "time_ratio"]
os.makedirs(os.path.join(root, "benchmarks", "results"), exist_ok=True)
with open(os.path.join(root, "benchmarks", "results", "atlas.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
    w.writeheader()
    w.writerows(rows)

ok = [r for r in rows if r.get("certified")]
med = lambda k, rs=ok: statistics.median(r[k] for r in rs) if rs else float("nan")
fmt = lambda x: "%.3g" % x if isinstance(x, float) else str(x)
if a.only is None:
    svg_plot(os.path.join(root, "docs", "atlas_pareto.svg"), "Atlas: L2 stretch against seam length (--charts N)",
             "seam length / sqrt(area)", "L2 stretch",
             [(m, [(p[2], p[3]) for p in pts]) for m, pts in pareto.items()], logx=False)
    lines = ["# Atlases against one disc", "",
             "Written by `benchmarks/atlas.py` (do not edit by hand): every closed and open mesh of CGAL's data set "
             "(tests/data/cgal_meshes.txt), `cutfold texture FILE` (one disc, the default) and "
             "`cutfold texture FILE --charts auto` (each chart's L2 at most 1.1, gutter 2 texels at 1024) in the "
             "same run on this machine; a run whose first round took under %g s is the quickest of %d rounds. "
             "Seam lengths are over sqrt(area); the disc's is its cut's, each edge once." % (a.repeat_below, a.repeats), "",
             "| measure | closed: one disc | closed: atlas | open: one disc | open: atlas |", "|---|---|---|---|---|"]
    fam = {f: [r for r in rows if r["family"] == f] for f in ("closed", "open")}
    okf = {f: [r for r in fam[f] if r.get("certified")] for f in fam}
    def cells(label, disc, atlas):
        return "| %s | %s | %s | %s | %s |" % ((label,) + tuple(x for f in ("closed", "open") for x in (disc(f), atlas(f))))
    m = lambda k, rs: statistics.median(r[k] for r in rs if r.get(k) not in (None, "")) if any(r.get(k) not in (None, "") for r in rs) else float("nan")
    lines += [cells("meshes", lambda f: str(len(fam[f])), lambda f: "%d certified" % len(okf[f])),
              cells("median L2 stretch", lambda f: fmt(m("disc_l2", okf[f])), lambda f: fmt(m("atlas_l2", okf[f]))),
              cells("worst L2 stretch", lambda f: fmt(max((r["disc_l2"] for r in okf[f] if "disc_l2" in r), default=float("nan"))),
                    lambda f: fmt(max((r["atlas_l2"] for r in okf[f]), default=float("nan")))),
              cells("median seam length", lambda f: fmt(m("disc_seam", okf[f])), lambda f: fmt(m("seam", okf[f]))),
              cells("median charts", lambda f: "1", lambda f: fmt(m("charts", okf[f]))),
              cells("median coverage of the square", lambda f: "100%", lambda f: "%.1f%%" % (100 * m("coverage", okf[f]))),
              cells("gutter held (exact)", lambda f: "", lambda f: "%d of %d" % (sum(1 for r in okf[f] if r.get("gutter_held")), len(okf[f]))),
              cells("float32 injective (exact)", lambda f: "", lambda f: "%d of %d" % (sum(1 for r in okf[f] if r.get("float32")), len(okf[f]))),
              cells("median time, atlas / disc", lambda f: "1", lambda f: "%.2f" % m("time_ratio", okf[f])),
              cells("worst time, atlas / disc", lambda f: "1", lambda f: "%.2f" % max((r["time_ratio"] for r in okf[f] if r.get("time_ratio") != ""), default=float("nan"))),
              cells("meshes whose atlas takes over 2x the disc", lambda f: "", lambda f: "%d" % sum(1 for r in okf[f] if r.get("time_ratio") != "" and r["time_ratio"] > 2))]
    lines += ["", "## Per mesh", "",
             "| family | mesh | charts | L2 disc | L2 atlas | worst chart | seam disc | seam atlas | coverage | float32 | disc s | atlas s | ratio |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["family"], r["mesh"], r.get("charts", "—"), fmt(r.get("disc_l2", "—")), fmt(r.get("atlas_l2", "—")),
            fmt(r.get("worst_chart_l2", "—")), r.get("disc_seam", "—"), r.get("seam", "—"),
            "%.1f%%" % (100 * r["coverage"]) if "coverage" in r else "—", r.get("float32", "—"), r["disc_seconds"],
            r["atlas_seconds"], r["time_ratio"]))
    lines += ["", "## Pareto front", "", "`--charts N`: L2 stretch against seam length ([plot](atlas_pareto.svg)).", "",
              "| mesh | N | charts | seam / sqrt(area) | L2 |", "|---|---|---|---|---|"]
    for m, pts in pareto.items():
        for n, c, seam, l2 in pts:
            lines.append("| %s | %d | %d | %.3g | %.4g |" % (m, n, c, seam, l2))
    open(os.path.join(root, "docs", "atlas_benchmark.md"), "w").write("\n".join(lines) + "\n")
