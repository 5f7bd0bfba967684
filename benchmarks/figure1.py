#!/usr/bin/env python3
"""The paper's Figure 1, reproduced: the simpler mappings it compares its
method with (a planar projection, Bier and Sloan's two-part mappings through
a sphere and a box) beside cutfold's default map, on a few of CGAL's meshes.
For each: the textured model (front view), the uv layout (faults marked for
the baselines, area ratio for cutfold's map), and certify's exact verdict.

Writes docs/images/figure1.png and docs/figure1.md.

    python3 benchmarks/figure1.py [--build BUILD] [--meshes a.off,b.off]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pngs  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
METHODS = [("planar", ["--projection", "planar"]), ("sphere", ["--projection", "sphere"]),
           ("cube", ["--projection", "cube"]), ("cutfold (default)", [])]
SIZE = 400


def halve(picture):
    """A picture at half size, each pixel the mean of four."""
    w, h, rows = picture
    out = []
    for y in range(0, h - 1, 2):
        a, b = rows[y], rows[y + 1]
        line = bytearray()
        for x in range(0, w - 1, 2):
            for k in range(3):
                i, j = 3 * x + k, 3 * (x + 1) + k
                line.append((a[i] + a[j] + b[i] + b[j] + 2) // 4)
        out.append(line)
    return w // 2, h // 2, out


def run(cutfold, mesh, out, extra):
    """cutfold texture on mesh (the built-in two-holed torus: "double-torus")."""
    source = [] if mesh == "double-torus" else [mesh]
    subprocess.run([cutfold, "texture"] + source + ["--out", out, "--picture-size", str(SIZE)] + extra, check=True,
                   capture_output=True, text=True)
    name = os.path.splitext(os.path.basename(mesh))[0]
    cert = json.load(open(os.path.join(out, name + ".certificate.json")))
    front = pngs.crop(pngs.read(os.path.join(out, name + ".png")), 0, 0, SIZE, SIZE)
    layout = pngs.read(os.path.join(out, name + ".drawing.png"))
    return cert, front, layout


def verdict(cert):
    if "projection" in cert:
        return ("**not injective**: %d flipped, %d overlapping face pairs" % (cert["flipped"], cert["overlapping_pairs"])
                if not cert["injective"] else "injective"), cert["reused_share"], cert["quality"]["l2_stretch"]
    return "certified bijective (%s)" % cert["arithmetic"], 0.0, cert["quality"]["l2_stretch"]


def fmt(x):
    return "inf" if x is None else "%.3g" % x


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--meshes", default="double-torus,elephant.off,elk.off",
                    help="files of CGAL's data set; double-torus: the built-in two-holed torus of Figure 1")
    a = ap.parse_args()
    cutfold = os.path.join(a.build, "cutfold")
    data = os.path.join(a.build, "cgal-data", "data", "meshes")
    cells, table = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for mesh in a.meshes.split(","):
            fronts, layouts = [], []
            for label, extra in METHODS:
                path = mesh if mesh == "double-torus" else os.path.join(data, mesh)
                cert, front, layout = run(cutfold, path, os.path.join(tmp, mesh, label[:6]), extra)
                fronts.append(halve(front))
                layouts.append(halve(layout))
                v, reused, l2 = verdict(cert)
                table.append("| %s | %s | %s | %.1f%% | %s |" % (mesh, label, v, 100 * reused, fmt(l2)))
            cells += fronts + layouts
    os.makedirs(os.path.join(ROOT, "docs", "images"), exist_ok=True)
    pngs.write(os.path.join(ROOT, "docs", "images", "figure1.png"), pngs.grid(cells, len(METHODS)))
    with open(os.path.join(ROOT, "docs", "figure1.md"), "w") as f:
        f.write("# The paper's Figure 1, reproduced\n\n"
                "Written by `benchmarks/figure1.py` (do not edit by hand). Columns: `cutfold texture --projection "
                "planar`, `sphere`, `cube` (the baselines of the paper's Figure 1: a planar projection and Bier and "
                "Sloan's two-part mappings, docs/projections.md) and `cutfold texture` with its defaults; the first row is "
                "the built-in two-holed torus, Figure 1's own surface. Per mesh, "
                "the textured model's front view above its uv layout (the baselines' faces at fault marked as "
                "`certify --picture` marks them: overlapping dark purple, flipped red; cutfold's drawing coloured by "
                "area ratio).\n\n![Figure 1: planar, sphere, cube, cutfold](images/figure1.png)\n\n"
                "Each verdict is `certify`'s, exact, on the written OBJ; *reused* is the share of the uv area lying "
                "over other faces (texels that serve two places of the surface); L2 is Sander et al.'s stretch (inf "
                "where a face is flipped or of zero area).\n\n"
                "| mesh | mapping | verdict | reused | L2 stretch |\n|---|---|---|---|---|\n")
        f.write("\n".join(table) + "\n")
    print("wrote docs/images/figure1.png, docs/figure1.md")


if __name__ == "__main__":
    main()
