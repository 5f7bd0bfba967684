#!/usr/bin/env python3
"""The benchmark of drawing algorithms: every closed mesh of CGAL's data set
(tests/data/cgal_meshes.txt), every `--drawing` of `cutfold texture` on the
default cut, and CGAL's parameterizers on the same disc with the same square
boundary (bench_peer_maps on the tutte run's OBJ: barycentric, mean value
coordinates, discrete conformal with the fixed border; LSCM and ARAP with
free borders), in one run.

    python3 benchmarks/drawings.py [--build build] [--meshes a.off,b.off|none] [--timeout 300]
                                   [--generated 2,4,8,16,32,64] [--name drawings] [--from-csv] [--only btt,...]
                                   [--append] [--skip optimized,...]

The generated run of docs/benchmarks.md: --meshes none --generated 2,4,8,16,32,64 --name drawings-generated.

Per mesh and algorithm: wall time and peak memory of the process, the
drawing stage's own time (the certificate's solve + optimize), the
certificate's verdict and arithmetic, and the quality report (L2 and Linf
stretch, area and angle distortion, smallest face over the mean, faces below
one texel of 4096^2, the lattice grid). Peers: CGAL's own time, their
flipped and zero-area faces counted exactly, the same quality measure.
Generated meshes from 1k to 1M faces are timed by bench_scaling
(benchmarks/results/scaling.csv), which this script plots with the data set.

Writes benchmarks/results/drawings.csv, drawings.md (the tables docs/benchmarks.md
shows) and two SVG plots: drawings-time.svg (time against faces, log-log,
one series per algorithm) and drawings-distortion.svg (L2 stretch and area
distortion per algorithm over the data set).
"""
import argparse, csv, json, math, os, statistics, subprocess, sys, tempfile, time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--meshes", default="")
ap.add_argument("--timeout", type=float, default=300)
ap.add_argument("--arap-limit", type=int, default=60000, help="skip CGAL's ARAP above this many faces (its iterations dominate)")
ap.add_argument("--from-csv", action="store_true", help="rewrite the tables and plots from drawings.csv")
ap.add_argument("--generated", default="", help="also generated genus-2 plates at these resolutions (e.g. 2,4,8,16,32,64: "
                "about 1k to 1M faces), written by build/benchmarks/generate_plate")
ap.add_argument("--name", default="drawings", help="base name of the results (CSV, Markdown, plots)")
ap.add_argument("--only", default="", help="run only these drawings (comma-separated), keeping the other rows of drawings.csv")
ap.add_argument("--append", action="store_true",
                help="keep the rows of the CSV for meshes not run now (add a size to an earlier generated run)")
ap.add_argument("--skip", default="", help="drawings not run (comma-separated; e.g. optimized on a 1M-face plate), "
                                            "recorded as skipped; the peers still run")
a = ap.parse_args()
results = os.path.join(root, "benchmarks", "results")
os.makedirs(results, exist_ok=True)
data = os.path.join(a.build, "cgal-data", "data", "meshes")
exe = os.path.join(a.build, "cutfold")
peer_exe = os.path.join(a.build, "benchmarks", "bench_peer_maps")
drawings = ["tutte", "chiba", "relax", "fpp", "schnyder", "weighted-schnyder", "btt", "optimized"]
peers = ["barycentric", "mvc", "dcm", "lscm", "arap"]
keys = ["mesh", "algorithm", "exit", "seconds", "peak_mb", "drawing_ms", "faces", "certified", "arithmetic", "bits",
        "doubles_certified", "flipped", "zero_area", "l2", "linf", "area_distortion", "angle_distortion_mean",
        "min_area_over_mean", "below_texel", "starved_share", "grid"]


def run(args):
    """Runs a command; returns (exit code or 'timeout', wall seconds, peak RSS in MB, stdout)."""
    t0 = time.time()
    with tempfile.TemporaryFile() as out:
        p = subprocess.Popen(args, stdout=out, stderr=subprocess.DEVNULL)
        deadline = t0 + a.timeout
        while True:
            pid, status, usage = os.wait4(p.pid, os.WNOHANG)
            if pid:
                break
            if time.time() > deadline:
                p.kill()
                os.wait4(p.pid, 0)
                return "timeout", time.time() - t0, None, ""
            time.sleep(0.02)
        out.seek(0)
        return os.waitstatus_to_exitcode(status), time.time() - t0, usage.ru_maxrss / 1024, out.read().decode()


def parsed(v):
    if v in ("", None): return None
    if v in ("True", "False"): return v == "True"
    try: return int(v)
    except ValueError: pass
    try: return float(v)
    except ValueError: return v


rows = []
only = [d for d in a.only.split(",") if d]
skip = [d for d in a.skip.split(",") if d]
if a.from_csv or a.append or only:
    # The earlier rows; each mesh run below replaces its own rows (with
    # --only, just the rows of those drawings).
    rows = [{k: parsed(v) for k, v in r.items()} for r in csv.DictReader(open(os.path.join(results, a.name + ".csv")))]
if not a.from_csv:
    if a.meshes == "none":
        meshes = []
    elif a.meshes:
        meshes = a.meshes.split(",")
    else:
        meshes = [l.split()[1] for l in open(os.path.join(root, "tests", "data", "cgal_meshes.txt"))
                  if l.split() and l.split()[0] == "closed"]
    gen_dir = tempfile.mkdtemp(prefix="cutfold-plates-")
    generated = {}
    for res in [int(r) for r in a.generated.split(",") if r]:
        path = os.path.join(gen_dir, "plate-r%d.off" % res)
        subprocess.run([os.path.join(a.build, "benchmarks", "generate_plate"), path, str(res)], check=True)
        generated["plate-r%d.off" % res] = path
        meshes.append("plate-r%d.off" % res)
    for m in meshes:
        stem = os.path.splitext(m)[0]
        source = generated.get(m, os.path.join(data, m))
        with tempfile.TemporaryDirectory() as d:
            rows = [r for r in rows if not (r["mesh"] == m and (not only or r["algorithm"] in only))]
            for alg in (only or drawings):
                if alg in skip:
                    rows.append({"mesh": m, "algorithm": alg, "exit": "skipped"})
                    continue
                out = os.path.join(d, alg)
                args = [exe, "texture", source, "--out", out, "--drawing", alg, "--picture-size", "64"]
                if alg == "tutte": args += ["--weights", "uniform"]
                code, wall, peak, _ = run(args)
                row = {"mesh": m, "algorithm": alg, "exit": code, "seconds": round(wall, 3),
                       "peak_mb": None if peak is None else round(peak, 1)}
                cert = os.path.join(out, stem + ".certificate.json")
                if code == 0 and os.path.exists(cert):
                    j = json.load(open(cert))
                    q, tm = j["quality"], j["timings_ms"]
                    row.update({"drawing_ms": round(tm["solve"] + tm.get("optimize", 0), 3), "faces": j["faces_checked"],
                                "certified": j["bijective"], "arithmetic": j["arithmetic"], "bits": j["drawing"].get("bits"),
                                "doubles_certified": j["obj_doubles_bijective"], "flipped": 0, "zero_area": 0,
                                "l2": q["l2_stretch"], "linf": q["linf_stretch"], "area_distortion": q["area_distortion"],
                                "angle_distortion_mean": q["angle_distortion_mean"],
                                "min_area_over_mean": q["min_area_over_mean"], "below_texel": q["faces_below_texel"],
                                "starved_share": q["starved_share"],
                                "grid": "x".join(map(str, q["lattice_grid"])) if q.get("lattice_grid") else None})
                rows.append(row)
                print(row, file=sys.stderr, flush=True)
            obj = os.path.join(d, "tutte", stem + ".obj")
            faces = next((r["faces"] for r in rows if r["mesh"] == m and r.get("faces")), 0) or 0
            if os.path.exists(obj) and os.path.exists(peer_exe) and not only:
                args = [peer_exe, obj] + (["--no-arap"] if faces > a.arap_limit else [])
                code, wall, peak, text = run(args)
                try:
                    pj = json.loads(text.strip().splitlines()[-1])
                except (ValueError, IndexError):
                    pj = {}
                for p in peers:
                    r = pj.get(p)
                    row = {"mesh": m, "algorithm": "cgal-" + p, "exit": code if r else "skipped",
                           "peak_mb": round(peak, 1) if peak else None}
                    if r:
                        row.update({"drawing_ms": round(r["ms"], 3), "seconds": round(r["ms"] / 1000, 3), "faces": faces,
                                    "certified": r.get("bijective"), "arithmetic": "double", "bits": 53,
                                    "doubles_certified": r.get("bijective"), "flipped": r.get("flipped"),
                                    "zero_area": r.get("zero_area"), "l2": r.get("l2"), "linf": r.get("linf"),
                                    "area_distortion": r.get("area_distortion"),
                                    "angle_distortion_mean": r.get("angle_distortion_mean"),
                                    "min_area_over_mean": r.get("min_area_over_mean"),
                                    "below_texel": r.get("faces_below_texel"), "starved_share": r.get("starved_share")})
                    rows.append(row)
                    print(row, file=sys.stderr, flush=True)
    order = {alg: k for k, alg in enumerate(drawings + ["cgal-" + p for p in peers])}
    meshes_order = list(dict.fromkeys(r["mesh"] for r in rows))
    rows.sort(key=lambda r: (meshes_order.index(r["mesh"]), order.get(r["algorithm"], 99)))
    with open(os.path.join(results, a.name + ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k) for k in keys})

algorithms = drawings + ["cgal-" + p for p in peers]


def fin(x):
    return float("inf") if x is None else float(x)


def g3(x):
    return "inf" if x is None or x == float("inf") else "%.3g" % x


def med(xs):
    return statistics.median(xs) if xs else None


lines = ["| algorithm | meshes run | certified (exact) | doubles certified | median flipped + zero-area | median L2 stretch "
         "| median area distortion | median angle distortion | median starved | median faces below a texel "
         "| median drawing ms | median peak MB |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
for alg in algorithms:
    rs = [r for r in rows if r["algorithm"] == alg and r.get("exit") == 0 and r.get("faces")]
    if not rs: continue
    lines.append("| %s | %d | %d | %d | %s | %s | %s | %s | %s | %s | %s | %s |" % (
        alg, len(rs), sum(1 for r in rs if r.get("certified")), sum(1 for r in rs if r.get("doubles_certified")),
        g3(med([(r.get("flipped") or 0) + (r.get("zero_area") or 0) for r in rs])),
        g3(med([fin(r.get("l2")) for r in rs])), g3(med([fin(r.get("area_distortion")) for r in rs])),
        g3(med([fin(r.get("angle_distortion_mean")) for r in rs])),
        "%.2f%%" % (100 * med([r.get("starved_share") or 0 for r in rs])),
        g3(med([r.get("below_texel") or 0 for r in rs])), g3(med([r["drawing_ms"] for r in rs if r.get("drawing_ms") is not None])),
        g3(med([r["peak_mb"] for r in rs if r.get("peak_mb")]))))
by = {}
for r in rows:
    by.setdefault(r["mesh"], {})[r["algorithm"]] = r
better = [m for m, d in by.items() if d.get("schnyder", {}).get("area_distortion") is not None
          and fin(d.get("weighted-schnyder", {}).get("area_distortion")) < fin(d["schnyder"]["area_distortion"])]
both = [m for m, d in by.items() if d.get("schnyder", {}).get("exit") == 0 and d.get("weighted-schnyder", {}).get("exit") == 0]
lattice_ok = [r for r in rows if r["algorithm"] in ("fpp", "schnyder", "weighted-schnyder", "btt") and r.get("exit") == 0]
summary = ["",
           "weighted Schnyder's area distortion below Schnyder's: %d of %d meshes" % (len(better), len(both)),
           "lattice drawings certified in their written doubles: %d of %d runs" % (
               sum(1 for r in lattice_ok if r.get("doubles_certified")), len(lattice_ok)),
           "failed or timed out: %s" % (", ".join("%s %s (%s)" % (r["mesh"], r["algorithm"], r["exit"]) for r in rows
                                                 if r.get("exit") not in (0, "skipped")) or "none")]
per_mesh = ["", "| mesh | faces | " + " | ".join(algorithms) + " |", "|---|---|" + "---|" * len(algorithms)]
for m, d in by.items():
    faces = next((r.get("faces") for r in d.values() if r.get("faces")), "-")
    cells = []
    for alg in algorithms:
        r = d.get(alg)
        if not r or r.get("exit") != 0:
            cells.append("-" if not r else str(r.get("exit")))
        else:
            cells.append("%s%s" % (g3(r.get("l2")), "" if r.get("certified") else " ✗"))
    per_mesh.append("| %s | %s | %s |" % (m, faces, " | ".join(cells)))
text = "\n".join(lines + summary) + "\n\nL2 stretch per mesh (✗: not bijective, exactly):\n" + "\n".join(per_mesh) + "\n"
open(os.path.join(results, a.name + ".md"), "w").write(text)
print(text)

# Plots, hand-written SVG (benchmarks/plots.py: no plotting library needed).
from plots import colours, svg_plot


# Time against faces: the generated plates (bench_scaling, lines) and the data set (points, drawing stage time).
series = []
scaling = os.path.join(results, "scaling.csv")
if os.path.exists(scaling):
    sc = list(csv.DictReader(open(scaling)))
    for alg in dict.fromkeys(r["algorithm"] for r in sc):
        series.append(("%s (generated)" % alg, [(float(r["faces"]), float(r["ms"])) for r in sc if r["algorithm"] == alg]))
svg_plot(os.path.join(results, a.name + "-time.svg"), "drawing time against size (generated genus-2 plates, bench_scaling)",
         "faces", "ms", series)
series = [(alg, [(float(r["faces"]), float(r["drawing_ms"])) for r in rows
                 if r["algorithm"] == alg and r.get("exit") == 0 and r.get("drawing_ms")]) for alg in algorithms]
svg_plot(os.path.join(results, a.name + "-time-dataset.svg"), "drawing stage time on CGAL's data set (peers: CGAL's own time)",
         "faces", "ms", series)
# Distortion per algorithm: one column per algorithm, one dot per mesh (L2 stretch, log scale; red: not bijective).
W, H, L, T, B = 900, 420, 70, 40, 110
vals = [(k, fin(r.get("l2")), r.get("certified")) for k, alg in enumerate(algorithms) for r in rows
        if r["algorithm"] == alg and r.get("exit") == 0 and r.get("faces")]
finite = [v for _, v, _ in vals if v != float("inf") and v > 0]
if finite:
    y0, y1 = math.floor(math.log10(min(finite))), math.ceil(math.log10(max(finite)))
    y1 = max(y1, y0 + 1)
    Y = lambda v: H - B - (math.log10(v) - y0) / (y1 - y0) * (H - T - B)
    step = (W - L - 20) / len(algorithms)
    o = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">' % (W, H),
         '<rect width="100%" height="100%" fill="white"/>',
         '<text x="%d" y="22" font-size="15">L2 stretch per algorithm over CGAL\'s closed meshes (one dot per mesh; red: not bijective; top row: infinite)</text>' % L]
    for e in range(y0, y1 + 1):
        o.append('<line x1="%d" x2="%d" y1="%.1f" y2="%.1f" stroke="#ddd"/><text x="%d" y="%.1f" text-anchor="end">1e%d</text>'
                 % (L, W - 20, Y(10 ** e), Y(10 ** e), L - 5, Y(10 ** e) + 4, e))
    for k, alg in enumerate(algorithms):
        cx = L + step * (k + 0.5)
        o.append('<text x="%.1f" y="%d" transform="rotate(40 %.1f %d)">%s</text>' % (cx - 10, H - B + 14, cx - 10, H - B + 14, alg))
        ms = sorted(v for kk, v, _ in vals if kk == k and v != float("inf"))
        if ms:
            o.append('<line x1="%.1f" x2="%.1f" y1="%.1f" y2="%.1f" stroke="black" stroke-width="2"/>' % (cx - step * 0.35, cx + step * 0.35, Y(statistics.median(ms)), Y(statistics.median(ms))))
    for n, (k, v, ok) in enumerate(vals):
        cx = L + step * (k + 0.5) + ((n * 7919) % 21 - 10) * step / 60
        cy = Y(v) if v != float("inf") else T + 4
        o.append('<circle cx="%.1f" cy="%.1f" r="2.5" fill="%s" fill-opacity="0.7"/>' % (cx, cy, "#1f77b4" if ok else "#d62728"))
    o.append("</svg>")
    open(os.path.join(results, a.name + "-distortion.svg"), "w").write("\n".join(o))
