#!/usr/bin/env python3
"""certify on maps of a million triangles: valid, stacked, random.

Writes, in a temporary folder, three OBJ maps of about 1M triangles and
times `cutfold certify` on each (wall time and peak memory of the command):

  valid    a 707 x 707 grid drawn as itself (injective);
  stacked  a strip whose every triangle uses the same three vt (every pair
           overlaps: the search stops at its cap);
  random   every triangle its own three random vt in the unit square.

Writes benchmarks/results/certify_overlaps.csv and docs/certify_benchmark.md.

    python3 benchmarks/certify_overlaps.py [--build build] [--triangles 1000000]
"""
import argparse, csv, os, random, subprocess, tempfile, time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--triangles", type=int, default=1000000)
a = ap.parse_args()
exe = os.path.join(a.build, "cutfold")


def valid(path, n):
    N = int((n / 2) ** 0.5)
    with open(path, "w") as f:
        for j in range(N + 1):
            f.write("".join(f"v {i} {j} 0\n" for i in range(N + 1)))
        for j in range(N + 1):
            f.write("".join(f"vt {i / N!r} {j / N!r}\n" for i in range(N + 1)))
        for j in range(N):
            for i in range(N):
                p = j * (N + 1) + i + 1
                q, r, s = p + 1, p + N + 2, p + N + 1
                f.write(f"f {p}/{p} {q}/{q} {r}/{r}\nf {p}/{p} {r}/{r} {s}/{s}\n")
    return 2 * N * N


def strip(path, n, stacked):
    m = n // 2
    rng = random.Random(1)
    with open(path, "w") as f:
        for i in range(m + 1):
            f.write(f"v {i} 0 0\nv {i} 1 0\n")
        if stacked:
            f.write("vt 0 0\nvt 1 0\nvt 0 1\n")
        else:
            f.write("".join(f"vt {rng.random()!r} {rng.random()!r}\n" for _ in range(6 * m)))
        for i in range(m):
            p, q, r, s = 2 * i + 1, 2 * i + 3, 2 * i + 4, 2 * i + 2
            if stacked:
                f.write(f"f {p}/1 {q}/2 {r}/3\nf {p}/1 {r}/2 {s}/3\n")
            else:
                t = 6 * i
                f.write(f"f {p}/{t + 1} {q}/{t + 2} {r}/{t + 3}\nf {p}/{t + 4} {r}/{t + 5} {s}/{t + 6}\n")
    return 2 * m


rows = []
with tempfile.TemporaryDirectory() as tmp:
    for name, make in (("valid", lambda p: valid(p, a.triangles)),
                       ("stacked", lambda p: strip(p, a.triangles, True)),
                       ("random", lambda p: strip(p, a.triangles, False))):
        path = os.path.join(tmp, name + ".obj")
        tris = make(path)
        t0 = time.monotonic()
        p = subprocess.Popen([exe, "certify", path], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        out = p.stdout.read()
        _, status, usage = os.wait4(p.pid, 0)
        wall = time.monotonic() - t0
        verdict = "injective" if ": injective" in out else "not injective"
        capped = "stopped after" in out
        rows.append({"map": name, "triangles": tris, "exit": os.waitstatus_to_exitcode(status), "verdict": verdict,
                     "pairs_capped": capped, "seconds": round(wall, 2), "peak_mb": round(usage.ru_maxrss / 1024)})
        print(rows[-1])

os.makedirs(os.path.join(root, "benchmarks", "results"), exist_ok=True)
with open(os.path.join(root, "benchmarks", "results", "certify_overlaps.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
md = ["# certify on a million triangles", "",
      "Written by `benchmarks/certify_overlaps.py` (do not edit by hand): `cutfold certify` on three generated maps, "
      "wall time and peak memory of the command. The pair search stops once "
      "`UvMapVerdict::kPairCap` (100000) face pairs are at fault; the verdict needs one, and the report's counts "
      "then say \"at least\".", "",
      "| map | triangles | verdict | pair search capped | seconds | peak MB |", "|---|---|---|---|---|---|"]
for r in rows:
    md.append(f"| {r['map']} | {r['triangles']} | {r['verdict']} | {'yes' if r['pairs_capped'] else 'no'} | "
              f"{r['seconds']} | {r['peak_mb']} |")
md.append("")
with open(os.path.join(root, "docs", "certify_benchmark.md"), "w") as f:
    f.write("\n".join(md))
