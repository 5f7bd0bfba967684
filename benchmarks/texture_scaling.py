#!/usr/bin/env python3
"""How `cutfold texture` scales: the default against the paper's method on
scan-sized surfaces, in the same run.

The inputs are CGAL meshes midpoint-subdivided k times (each triangle
becomes four; the shape is the same, the faces grow 4^k): bunny00.off (k
= 0, 1, 2: 75k to 1.2M faces), eight.off (k = 3, 4, 5: 41k to 649k) and
elephant.off (k = 2, 3, 4: 89k to 1.4M), those up to --max-faces. Each runs
three ways, one after the other: the default, the default with its
optimizer started from the Tutte drawing (or the polished one) instead of
a proxy (`--multilevel 0`, the single-level optimizer), and the paper's
method (`--cut paper --weights uniform`: the paper's cut and one Tutte
solve, the floor of any map of the surface). A mesh whose first round of
the three took less than --repeat-below seconds (30) runs --repeats rounds
(3) in turn, and per method the quickest run is kept: one run slowed by
the machine moved a ratio by half. Collected per run: wall time, peak memory
(/usr/bin/time), the certificate's stage times, L2 stretch, whether the
doubles and float32 certify. Writes benchmarks/results/texture_scaling.csv,
docs/texture_scaling.md and docs/images/texture-scaling.svg (time against
faces, both methods, log-log).

    /usr/bin/python3 benchmarks/texture_scaling.py [--build build] [--max-faces 1500000] [--timeout 1800]
        [--repeats 3] [--repeat-below 30]

(Debian's python3: NumPy subdivides, the build's module reads the meshes.)
"""
import argparse, csv, json, os, subprocess, sys, tempfile, time

import numpy as np

from plots import svg_plot

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--max-faces", type=int, default=1500000)
ap.add_argument("--timeout", type=float, default=1800)
ap.add_argument("--repeats", type=int, default=3, help="rounds of the three methods on a mesh whose first round is quick")
ap.add_argument("--repeat-below", type=float, default=30,
                help="seconds: a mesh whose first round of the three methods took less is run --repeats rounds")
a = ap.parse_args()
sys.path.insert(0, os.path.join(a.build, "python"))
import cutfold  # noqa: E402  (the build's module reads the meshes)

data = os.path.join(a.build, "cgal-data", "data", "meshes")
exe = os.path.join(a.build, "cutfold")
cache = os.path.join(a.build, "scaling-meshes")
os.makedirs(cache, exist_ok=True)
PLAN = [("bunny00.off", (0, 1, 2)), ("eight.off", (3, 4, 5)), ("elephant.off", (2, 3, 4))]


def subdivide(V, F):
    """One midpoint subdivision: each triangle into four, edge midpoints shared."""
    e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    edges, inverse = np.unique(e, axis=0, return_inverse=True)
    mid = len(V) + inverse.reshape(3, -1).T  # midpoints of 01, 12, 20
    V = np.vstack([V, (V[edges[:, 0]] + V[edges[:, 1]]) / 2])
    a_, b_, c_ = F.T
    m01, m12, m20 = mid.T
    F = np.vstack([np.c_[a_, m01, m20], np.c_[m01, b_, m12], np.c_[m20, m12, c_], np.c_[m01, m12, m20]])
    return V, F


def mesh_file(name, k):
    path = os.path.join(cache, f"{os.path.splitext(name)[0]}-x{k}.off")
    if not os.path.exists(path):
        V, F = cutfold.load(os.path.join(data, name))
        for _ in range(k):
            V, F = subdivide(V, F)
        with open(path + ".tmp", "w") as f:
            f.write(f"OFF\n{len(V)} {len(F)} 0\n")
            np.savetxt(f, V, fmt="%.17g")
            np.savetxt(f, np.c_[np.full(len(F), 3), F], fmt="%d")
        os.replace(path + ".tmp", path)
    with open(path) as f:
        f.readline()
        faces = int(f.readline().split()[1])
    return path, faces


def run(path, extra):
    with tempfile.TemporaryDirectory() as out:
        cmd = ["/usr/bin/time", "-f", "%M", exe, "texture", path, "--out", out, "--picture-size", "64", *extra]
        t = time.perf_counter()
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=a.timeout)
        except subprocess.TimeoutExpired:
            return {"exit": "timeout", "seconds": a.timeout}
        seconds = time.perf_counter() - t
        row = {"exit": r.returncode, "seconds": round(seconds, 2),
               "peak_kb": int(r.stderr.strip().splitlines()[-1]) if r.stderr.strip() else None}
        certs = [f for f in os.listdir(out) if f.endswith(".certificate.json")]
        if r.returncode == 0 and certs:
            c = json.load(open(os.path.join(out, certs[0])))
            ml = (c.get("drawing") or {}).get("multilevel")
            row.update(l2=c["quality"]["l2_stretch"], bijective=c["bijective"],
                       float32=c["float32_bijective"],
                       stages={k: round(v) for k, v in c["timings_ms"].items()},
                       proxy_faces=ml["proxy_faces"] if ml and ml["carried"] else None)
        return row


METHODS = (("default", []), ("single-level", ["--multilevel", "0"]),
           ("paper", ["--cut", "paper", "--weights", "uniform"]))
rows = []
for name, levels in PLAN:
    for k in levels:
        path, faces = mesh_file(name, k)
        if faces > a.max_faces:
            continue
        # The three methods in turn, again while the first round took less
        # than --repeat-below seconds, up to --repeats rounds; per method
        # the quickest run is kept (one slowed run moves a ratio by half).
        best = {}
        for round_ in range(a.repeats):
            for method, extra in METHODS:
                r = run(path, extra)
                r.update(mesh=name, subdivisions=k, faces=faces, method=method, runs=round_ + 1)
                print(r, flush=True)
                if method not in best or (r["exit"] == 0 and r["seconds"] < best[method]["seconds"]):
                    best[method] = r
                best[method]["runs"] = round_ + 1
            if round_ == 0 and sum(best[m]["seconds"] for m, _ in METHODS) >= a.repeat_below:
                break
        rows.extend(best[m] for m, _ in METHODS)

os.makedirs(os.path.join(root, "benchmarks", "results"), exist_ok=True)
fields = ["mesh", "subdivisions", "faces", "method", "exit", "seconds", "runs", "peak_kb", "l2", "bijective",
          "float32", "proxy_faces", "stages"]
with open(os.path.join(root, "benchmarks", "results", "texture_scaling.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=fields)
    w.writeheader()
    for r in rows:
        w.writerow({k: (json.dumps(r[k]) if k == "stages" else r.get(k)) for k in fields})


def slowest(stages):
    if not stages:
        return ""
    k = max(stages, key=stages.get)
    return f"{k} {stages[k] / 1000:.1f} s"


lines = ["# How `texture` scales: the default against the paper's method", "",
         "Written by `benchmarks/texture_scaling.py` (do not edit by hand): CGAL meshes midpoint-subdivided k "
         "times, each mapped by the default, by the default with the single-level optimizer (`--multilevel 0`: "
         "started from the polished Tutte drawing, not from a proxy; docs/multilevel.md) and by the paper's method "
         "(`--cut paper --weights uniform`), one after the other on this machine; a mesh whose first round of the "
         f"three took less than {a.repeat_below:g} s ran {a.repeats} rounds in turn, and each time is the quickest "
         "of its method's runs (the runs column). Peak memory is the process's "
         "maximum resident set. The proxy column gives the faces of the proxy the default started from (none: "
         "the disc is below `--multilevel`, 20,000 faces by default, its Tutte start is near the optimum, energy "
         "6 or less, or the proxy was refused: docs/multilevel.md).", "",
         "| mesh | k | faces | runs | paper (s) | default (s) | default / paper | single-level (s) | "
         "default / single-level | default L2 | single-level L2 | paper L2 | proxy faces | "
         "default certified (doubles, float32) | default peak (bytes per face) | default's slowest stage |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
series = {}
for name, levels in PLAN:
    for k in levels:
        d = next((r for r in rows if r["mesh"] == name and r["subdivisions"] == k and r["method"] == "default"), None)
        p = next((r for r in rows if r["mesh"] == name and r["subdivisions"] == k and r["method"] == "paper"), None)
        s1 = next((r for r in rows if r["mesh"] == name and r["subdivisions"] == k and r["method"] == "single-level"),
                  None)
        if not d or not p or not s1:
            continue
        ok = d["exit"] == 0 and p["exit"] == 0
        ratio = f"{d['seconds'] / p['seconds']:.1f}x" if ok else ""
        ratio1 = f"{d['seconds'] / s1['seconds']:.2f}x" if d["exit"] == 0 and s1["exit"] == 0 else ""
        per_face = f"{1024 * d['peak_kb'] / d['faces']:.0f}" if d.get("peak_kb") else ""
        cert = f"{d.get('bijective')}, {d.get('float32')}" if d["exit"] == 0 else str(d["exit"])
        lines.append(f"| {name} | {k} | {d['faces']} | {d.get('runs', 1)} | {p['seconds'] if p['exit'] == 0 else p['exit']} | "
                     f"{d['seconds'] if d['exit'] == 0 else d['exit']} | {ratio} | "
                     f"{s1['seconds'] if s1['exit'] == 0 else s1['exit']} | {ratio1} | "
                     f"{d.get('l2', float('nan')):.3f} | {s1.get('l2', float('nan')):.3f} | "
                     f"{p.get('l2', float('nan')):.3f} | {d.get('proxy_faces') or 'none'} | {cert} | {per_face} | "
                     f"{slowest(d.get('stages'))} |")
        for r in (d, s1, p):
            if r["exit"] == 0:
                series.setdefault(f"{os.path.splitext(name)[0]}, {r['method']}", []).append((r["faces"], r["seconds"]))
lines += ["", "Time against faces: ![texture scaling](images/texture-scaling.svg)", ""]
with open(os.path.join(root, "docs", "texture_scaling.md"), "w") as f:
    f.write("\n".join(lines))
svg_plot(os.path.join(root, "docs", "images", "texture-scaling.svg"),
         "cutfold texture: wall time against faces (default, single-level, the paper's method)", "faces", "seconds",
         sorted(series.items()))
print("\n".join(lines))
