#!/usr/bin/env python3
"""Builds and runs the pipeline benchmark, measures the peak memory of whole
`cutfold texture` runs, and prints the docs/benchmarks.md table (ratios against CGAL's
Barycentric_mapping_parameterizer_3 measured in the same run).

    python3 benchmarks/run.py [--build build] [--min-time 1.0]
"""
import argparse, json, os, resource, subprocess, sys, tempfile

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--min-time", default="1.0")
a = ap.parse_args()
data = os.path.join(a.build, "cgal-data", "data", "meshes")
subprocess.run(["bash", os.path.join(root, "scripts", "setup.sh")], check=True)
subprocess.run(["cmake", "--build", a.build, "-j2", "--target", "bench_pipeline"], check=True)

out = subprocess.run([os.path.join(a.build, "benchmarks", "bench_pipeline"), data,
                      "--benchmark_format=json", "--benchmark_min_time=" + a.min_time],
                     check=True, capture_output=True, text=True)
lines = out.stdout.splitlines()
open_disc = [l for l in lines if l.startswith("open-disc")]
res = json.loads("\n".join(l for l in lines if not l.startswith("open-disc")))
t = {}
for b in res["benchmarks"]:
    mesh, stage = b["name"].split("/")[:2]
    t.setdefault(mesh, {})[stage] = b

def peak_mb(mesh):
    with tempfile.TemporaryDirectory() as d:
        # each measurement in its own child so ru_maxrss is that run's peak
        code = ("import resource,subprocess,sys;subprocess.run(sys.argv[1:],check=True,stdout=subprocess.DEVNULL);"
                "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
        kb = subprocess.run([sys.executable, "-c", code, os.path.join(a.build, "cutfold"), "texture",
                             os.path.join(data, mesh + ".off"), "--out", d],
                            check=True, capture_output=True, text=True).stdout.strip()
        return int(kb) / 1024

stages = ["load", "cut", "split", "place", "solve", "certify", "certified_drawing", "write", "peer_cgal_tutte"]
print("| mesh | " + " | ".join(stages) + " | (solve+certify)/peer | certified_drawing/peer | peer flipped / zero-area | texture peak MB |")
print("|" + "---|" * (len(stages) + 5))
for mesh, s in t.items():
    ms = {k: s[k]["real_time"] for k in stages if k in s}
    peer = ms["peer_cgal_tutte"]
    ratio = (ms["solve"] + ms["certify"]) / peer
    full = ms["certified_drawing"] / peer
    bits = int(s["certified_drawing"].get("bits", 53))
    pf = s["peer_cgal_tutte"]
    print(f"| {mesh} | " + " | ".join(f"{ms[k]:.1f}" for k in stages) +
          f" | {ratio:.3f} | {full:.3f} ({bits} bits) | {int(pf['flipped'])} / {int(pf['zero_area'])} | {peak_mb(mesh):.0f} |")
print()
print("| mesh | graph checks | Boost face traversal | Boyer-Myrvold | solve | graph checks / solve |")
print("|---|---|---|---|---|---|")
for mesh, s in t.items():
    g = s["graph_checks"]["real_time"]; solve = s["solve"]["real_time"]
    print(f"| {mesh} | {g:.1f} | {s['boost_face_traversal']['real_time']:.1f} | {s['boyer_myrvold']['real_time']:.1f} | {solve:.1f} | {g / solve:.3f} |")
print()
print("Peak memory (MB) after each stage, one fresh process per mesh:")
print()
print("| mesh | start | load | cut | split | place | solve | certify | write |")
print("|---|---|---|---|---|---|---|---|---|")
for mesh in t:
    mem = subprocess.run([os.path.join(a.build, "benchmarks", "bench_pipeline"), "--stage-memory",
                          os.path.join(data, mesh + ".off")], check=True, capture_output=True, text=True).stdout
    vals = [float(l.split()[1]) for l in mem.splitlines()]
    print(f"| {mesh} | " + " | ".join(f"{v:.0f}" for v in vals) + " |")
print()
for l in open_disc:
    print("- " + l[len("open-disc "):])
