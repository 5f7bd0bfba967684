#!/usr/bin/env python3
"""Map quality over CGAL's data set: the paper's method (--cut paper
--weights uniform), the stretch weights on the paper's cut (--cut paper
--weights stretch), the default (short-loops cut with augmentation,
optimized drawing), the default without augmentation (--augment 0: the
loops alone, for the L2 gained per unit of added seam), each run by the
`cutfold texture` command in the same run, and CGAL's mean value
coordinates (the default's square boundary) and ARAP (free boundary) on the
default's own disc (bench_peer_maps: cutfold's exact verdict on their
doubles, flips counted exactly). Writes benchmarks/results/quality.csv and
prints a Markdown table and a summary (medians, worst cases, time ratios
default / paper).

    python3 benchmarks/quality.py [--build build] [--family closed,open] [--timeout 600]
"""
import argparse, csv, json, os, statistics, subprocess, sys, tempfile, time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--family", default="closed,open")
ap.add_argument("--timeout", type=float, default=600)
ap.add_argument("--from-csv", action="store_true", help="print the tables from benchmarks/results/quality.csv without running")
a = ap.parse_args()
data = os.path.join(a.build, "cgal-data", "data", "meshes")
exe = os.path.join(a.build, "cutfold")
families = a.family.split(",")
entries = []
for line in open(os.path.join(root, "tests", "data", "cgal_meshes.txt")):
    p = line.split()
    if len(p) == 3 and p[0] in families:
        entries.append((p[0], p[1]))

methods = {"paper": ["--cut", "paper", "--weights", "uniform"],
           "stretch": ["--cut", "paper", "--weights", "stretch"],
           "default": [],
           "loops": ["--augment", "0"]}
peer_exe = os.path.join(a.build, "benchmarks", "bench_peer_maps")
peer_keys = ["ok", "bijective", "flipped", "zero_area", "l2", "l2_unsigned", "starved_share", "ms", "status"]
rows = []
def parsed(v):
    if v in ("", None): return None
    if v in ("True", "False"): return v == "True"
    try: return int(v)
    except ValueError: pass
    try: return float(v)
    except ValueError: return v
if a.from_csv:
    rows = [{k: parsed(v) for k, v in r.items()} for r in csv.DictReader(open(os.path.join(root, "benchmarks", "results", "quality.csv")))]
    entries = []
for fam, f in entries:
    for name, args in methods.items():
        if fam == "open" and name in ("paper", "stretch"):
            continue  # the paper's cut needs a closed surface
        with tempfile.TemporaryDirectory() as d:
            t0 = time.time()
            try:
                r = subprocess.run([exe, "texture", os.path.join(data, f), "--out", d, "--picture-size", "64"] + args,
                                   capture_output=True, text=True, timeout=a.timeout)
                code = r.returncode
            except subprocess.TimeoutExpired:
                code = "timeout"
            wall = time.time() - t0
            stem = os.path.splitext(f)[0]
            cert = os.path.join(d, stem + ".certificate.json")
            row = {"family": fam, "mesh": f, "method": name, "exit": code, "seconds": round(wall, 3)}
            if os.path.exists(cert):
                j = json.load(open(cert))
                q = j.get("quality", {})
                row.update({"faces": j["faces_checked"], "bijective": j["bijective"],
                            "doubles_bijective": j["obj_doubles_bijective"],
                            "float32_bijective": j.get("float32_bijective"),
                            "l2": q.get("l2_stretch"), "linf": q.get("linf_stretch"), "l2_floor": q.get("l2_floor"),
                            "starved_share": q.get("starved_share"),
                            "below_texel": q.get("faces_below_texel"),
                            "seam_edges": j["cut"]["edges"], "seam_over_sqrt_area": j["cut"].get("length_over_sqrt_area")})
            obj = os.path.join(d, stem + ".obj")
            if name == "default" and os.path.exists(obj) and os.path.exists(peer_exe):
                try:
                    pr = subprocess.run([peer_exe, obj], capture_output=True, text=True, timeout=a.timeout)
                    pj = json.loads(pr.stdout.strip().splitlines()[-1])
                except (subprocess.TimeoutExpired, ValueError, IndexError):
                    pj = {"error": "peer run failed or timed out"}
                for peer in ("mvc", "arap"):
                    for k in peer_keys:
                        row[peer + "_" + k] = pj.get(peer, {}).get(k)
            rows.append(row)
            print(row, file=sys.stderr)

keys = ["family", "mesh", "method", "exit", "seconds", "faces", "bijective", "doubles_bijective", "float32_bijective",
        "l2", "linf", "l2_floor", "starved_share", "below_texel", "seam_edges", "seam_over_sqrt_area"] + \
       [p + "_" + k for p in ("mvc", "arap") for k in peer_keys]
os.makedirs(os.path.join(root, "benchmarks", "results"), exist_ok=True)
with open(os.path.join(root, "benchmarks", "results", "quality.csv") if not a.from_csv else os.devnull, "w", newline="") as out:
    w = csv.DictWriter(out, fieldnames=keys)
    w.writeheader()
    for r in rows:
        w.writerow({k: r.get(k) for k in keys})

def l2txt(x):
    return "inf" if x is None else ("%.3g" % x)

def floortxt(x):
    return "-" if x in (None, "") else ("%.3g" % float(x))

def fin(x):
    return float("inf") if x is None else x

def peer_ok(r, peer):
    # A peer's run that it reported failed (or that did not finish) is a
    # failure, shown as one, never as the map it left behind.
    return r.get(peer + "_ok") in (True, "True")

def peertxt(r, peer, key, extra):
    if r.get(peer + "_status") is None:
        return "-"
    if not peer_ok(r, peer):
        return "failed: " + str(r.get(peer + "_status"))
    return "%s (%s)" % (l2txt(r.get(key)), r.get(extra))

by = {}
for r in rows:
    by.setdefault(r["mesh"], {})[r["method"]] = r
gains = []
print("| mesh | faces | paper L2 | stretch L2 | default L2 (its cut's floor) | default starved | default doubles / float32 "
      "| seam / sqrt(area): loops -> default | L2 gained per unit of added seam "
      "| MVC L2 (bijective) | ARAP L2, unsigned (flipped faces), or its failure | time default / paper |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for m, d in by.items():
    de, pa, st, lo = d.get("default", {}), d.get("paper", {}), d.get("stretch", {}), d.get("loops", {})
    ratio = "%.2f" % (de["seconds"] / pa["seconds"]) if pa and pa.get("seconds") else "-"
    added = (de.get("seam_over_sqrt_area") or 0) - (lo.get("seam_over_sqrt_area") or 0)
    if lo.get("exit") == 0 and de.get("exit") == 0 and added > 1e-9:
        g = (fin(lo.get("l2")) - fin(de.get("l2"))) / added
        gains.append(g)
        gain = l2txt(g) if g != float("inf") else "inf"
    else:
        gain = "-"
    print("| %s | %s | %s | %s | %s (%s) | %.3g%% | %s / %s | %.3g -> %.3g | %s | %s | %s | %s |" % (
        m, de.get("faces", "-"), l2txt(pa.get("l2")) if pa else "-", l2txt(st.get("l2")) if st else "-",
        l2txt(de.get("l2")), floortxt(de.get("l2_floor")), 100 * (de.get("starved_share") or 0), de.get("doubles_bijective"),
        de.get("float32_bijective"), lo.get("seam_over_sqrt_area") or 0, de.get("seam_over_sqrt_area") or 0, gain,
        peertxt(de, "mvc", "mvc_l2", "mvc_bijective"), peertxt(de, "arap", "arap_l2_unsigned", "arap_flipped"),
        ratio))
for name in methods:
    l2 = [fin(r.get("l2")) for r in rows if r["method"] == name and r.get("exit") == 0]
    if l2:
        print("%s: %d maps, median L2 %.3g, worst %.3g, doubles bijective %d, float32 bijective %d" % (
            name, len(l2), statistics.median(l2), max(l2),
            sum(1 for r in rows if r["method"] == name and r.get("doubles_bijective")),
            sum(1 for r in rows if r["method"] == name and r.get("float32_bijective"))))
for peer, key in (("mvc", "mvc_l2"), ("arap", "arap_l2_unsigned")):
    ran = [r for r in rows if r["method"] == "default" and r.get(peer + "_status") is not None]
    ok = [r for r in ran if peer_ok(r, peer)]
    if ran:
        print("%s on the default's disc: %d runs, %d failed (the peer's own status), %d bijective (exact)%s" % (
            peer, len(ran), len(ran) - len(ok), sum(1 for r in ok if r.get(peer + "_bijective")),
            (", median L2 %.3g (%s), median flipped %g over the runs that succeeded" % (
                statistics.median([fin(r.get(key)) for r in ok]), key,
                statistics.median([r.get(peer + "_flipped") or 0 for r in ok]))) if ok else ""))
if gains:
    print("L2 gained per unit of added seam (seam over sqrt(area)): median %.3g over %d meshes where augmentation added seam"
          % (statistics.median(gains), len(gains)))
closed = [d for d in by.values() if d.get("default", {}).get("family") == "closed"]
def meets(r):
    return (r.get("exit") == 0 and r.get("doubles_bijective") and r.get("float32_bijective")
            and fin(r.get("l2")) <= 3 and (r.get("starved_share") or 0) < 0.001)
ratios = [d["default"]["seconds"] / d["paper"]["seconds"] for d in closed
          if d.get("paper", {}).get("seconds") and d["default"].get("exit") == 0]
print("closed meshes meeting every target (doubles and float32 bijective, L2 <= 3, starved < 0.1%%): %d of %d; misses: %s"
      % (sum(1 for d in closed if meets(d["default"])), len(closed),
         ", ".join("%s (L2 %s, its cut's floor %s, starved %.2g%%)" % (
                       d["default"]["mesh"], l2txt(d["default"].get("l2")), floortxt(d["default"].get("l2_floor")),
                       100 * (d["default"].get("starved_share") or 0))
                   for d in closed if not meets(d["default"]))))
if ratios:
    print("time default / paper over closed meshes: median %.2f, max %.2f, at most 5x on %d of %d"
          % (statistics.median(ratios), max(ratios), sum(1 for x in ratios if x <= 5), len(ratios)))
