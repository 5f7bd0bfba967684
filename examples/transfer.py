#!/usr/bin/env python3
"""Carries a function from one surface to another through cutfold's
certified correspondence (the common refinement of section 5).

    PYTHONPATH=build/python python3 examples/transfer.py A B [OUT.obj] [--drawing tutte]

Each vertex of the common refinement is one point on A (mo.on_a) and one on
B (mo.on_b), so any function on A's surface (here its height, the third
coordinate, normalized to [0, 1]) is read at on_a and drawn at on_b. OUT.obj
(default transfer.obj) is modified-B with a colour per vertex ("v x y z r g
b"), A's height shown on B; the correspondence is written beside it and
checked again by `cutfold verify-correspondence A B OUT.correspondence`.
"""
import os
import sys

import numpy as np
import cutfold

args = [a for a in sys.argv[1:] if not a.startswith("--")]
drawing = sys.argv[sys.argv.index("--drawing") + 1] if "--drawing" in sys.argv else "optimized"
if drawing in args:
    args.remove(drawing)
if len(args) < 2:
    sys.exit(__doc__)
a, b = args[0], args[1]
out = args[2] if len(args) > 2 else "transfer.obj"

VA, FA = cutfold.load(a)
VB, FB = cutfold.load(b)
mo = cutfold.morph(VA, FA, VB, FB, frames=2, drawing=drawing)
corr = mo.report["correspondence"]
print(f"{a} -> {b}: {len(mo.uv)} refinement vertices, {len(mo.triangles)} triangles, "
      f"correspondence {'holds' if corr['holds'] else 'FAILS'} ({len(corr['claims'])} claims checked exactly)")

height = mo.on_a[:, 2]
t = (height - height.min()) / max(np.ptp(height), 1e-300)
colour = np.stack([t, 0.2 + 0.6 * (1 - np.abs(2 * t - 1)), 1 - t], axis=1)
with open(out, "w") as f:
    f.write(f"# {b} refined, coloured by the height of {a} through the certified correspondence\n")
    for p, c in zip(mo.on_b, colour):
        f.write("v %.17g %.17g %.17g %.4f %.4f %.4f\n" % (*p, *c))
    for tri in mo.triangles + 1:
        f.write("f %d %d %d\n" % tuple(tri))
correspondence = os.path.splitext(out)[0] + ".correspondence"
mo.write_correspondence(correspondence)
# Every point of B that is a refinement vertex got a value: the transfer covers B.
print(f"wrote {out} and {correspondence}; A's height covers [{height.min():.4g}, {height.max():.4g}]")
