#!/usr/bin/env python3
"""The drawing algorithms side by side on meshes of CGAL's data set.

  python3 benchmarks/drawings.py [MESH ...]      (default: elk, homer, camel, bunny00)

For each mesh and each `--drawing` (tutte with uniform weights: the paper's;
relax; fpp; schnyder; weighted-schnyder; optimized: the default) it runs `cutfold texture` on the default
cut and prints a Markdown table: the certificate's verdict and arithmetic,
float32, L2 stretch, the share of starved faces, the drawing stage's own
time (solve + optimize, from the certificate) and the wall time of the run.
"""
import json, subprocess, sys, time, os
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
cli = os.path.join(root, "build", "cutfold")
data = os.path.join(root, "build", "cgal-data", "data", "meshes") + "/"
meshes = sys.argv[1:] or ["elk.off", "homer.off", "camel.off", "bunny00.off"]
print("| mesh | drawing | certified (arithmetic) | float32 | L2 stretch | area distortion | starved | drawing ms | total s |")
print("|---|---|---|---|---|---|---|---|---|")
for m in meshes:
    for d in ["tutte", "relax", "fpp", "schnyder", "weighted-schnyder", "optimized"]:
        out = os.path.join("/tmp", "cutfold-drawings", d)
        args = [cli, "texture", data + m, "--out", out, "--drawing", d, "--picture-size", "64"]
        if d == "tutte": args += ["--weights", "uniform"]
        t = time.time()
        r = subprocess.run(args, capture_output=True, text=True)
        el = time.time() - t
        name = os.path.splitext(m)[0]
        try:
            j = json.load(open(f"{out}/{name}.certificate.json"))
        except Exception as e:
            print(f"| {m} | {d} | error {r.returncode} {r.stderr.strip()[:60]} |"); continue
        q = j["quality"]; tm = j["timings_ms"]
        ms = tm["solve"] + tm.get("optimize", 0)
        l2 = q["l2_stretch"]
        ad = q.get("area_distortion")
        print(f"| {m} | {d} | {j['bijective']} ({j['arithmetic']}) | {j['float32_bijective']} | {l2 if l2 is None else round(l2,3)} | {ad if ad is None else f'{ad:.3g}'} | {100*q['starved_share']:.2f}% | {ms:.0f} | {el:.1f} |")
