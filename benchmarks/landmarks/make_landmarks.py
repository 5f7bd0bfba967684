#!/usr/bin/env python3
"""Writes the landmark files of the morph benchmark (benchmarks/landmarks/*.txt).

Each pair of CGAL meshes gets its features by one rule, from each mesh's own
pose, given below as (forward axis, forward sign, up axis, up sign):

  head  the vertex farthest forward          tail  the vertex farthest back
  feet  per quarter (front or back, left or right of the centroid), the
        vertex farthest down: front-left, front-right, back-left, back-right
  (eight landmarks: also the vertex farthest up, and the farthest up of the
  back half)

For upright figures (homer, man) "forward" is up: head = top, tail = the
lowest vertex between the feet is not used; the four "feet" are then the
extreme points of hands and feet (quarters of left/right and top/bottom,
farthest out sideways).

Usage: make_landmarks.py DATA_DIR   (CGAL's data/meshes)
"""
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent


def load_off(path):
    toks = []
    for line in open(path):
        toks += line.split("#")[0].split()
    assert toks[0].upper().endswith("OFF")
    nv = int(toks[1])
    return [tuple(map(float, toks[4 + 3 * k: 7 + 3 * k])) for k in range(nv)], nv


def used_vertices(path, nv):
    toks = []
    for line in open(path):
        toks += line.split("#")[0].split()
    nf = int(toks[2])
    i = 4 + 3 * nv
    used = set()
    for _ in range(nf):
        n = int(toks[i])
        used.update(int(x) for x in toks[i + 1: i + 1 + n])
        i += 1 + n
    return used


def animal(path, fa, fs, ua, us):
    V, nv = load_off(path)
    used = used_vertices(path, nv)
    idx = [i for i in range(nv) if i in used]
    c = [sum(V[i][k] for i in idx) / len(idx) for k in range(3)]
    F = [0, 0, 0]
    F[fa] = fs
    U = [0, 0, 0]
    U[ua] = us
    L = [F[1] * U[2] - F[2] * U[1], F[2] * U[0] - F[0] * U[2], F[0] * U[1] - F[1] * U[0]]

    def d(i, a):
        return sum((V[i][k] - c[k]) * a[k] for k in range(3))

    head = max(idx, key=lambda i: d(i, F))
    tail = min(idx, key=lambda i: d(i, F))
    feet = []
    for sf in (1, -1):
        for sl in (1, -1):
            q = [i for i in idx if sl * d(i, L) > 0 and sf * d(i, F) > 0]
            feet.append(min(q, key=lambda i: d(i, U)))
    top = max(idx, key=lambda i: d(i, U))
    back_top = max((i for i in idx if d(i, F) < 0), key=lambda i: d(i, U))
    return [head, tail] + feet + [top, back_top]


def figure(path, ua, us, la):
    """Upright figure: head (top), then the farthest-out points of the four
    quarters (top/bottom x left/right): hands and feet."""
    V, nv = load_off(path)
    used = used_vertices(path, nv)
    idx = [i for i in range(nv) if i in used]
    c = [sum(V[i][k] for i in idx) / len(idx) for k in range(3)]
    up = lambda i: us * (V[i][ua] - c[ua])
    side = lambda i: V[i][la] - c[la]
    head = max(idx, key=up)
    out = [head]
    for su in (1, -1):
        for sl in (1, -1):
            q = [i for i in idx if su * up(i) > 0 and sl * side(i) > 0]
            out.append(max(q, key=lambda i: sl * side(i) + (0 if su > 0 else -up(i))))
    return out


PAIRS = {
    # name: (mesh A, rule A, mesh B, rule B)
    "cow-bull": ("cow.off", ("animal", 0, 1, 1, 1), "bull.off", ("animal", 0, -1, 1, 1)),
    "cow-camel": ("cow.off", ("animal", 0, 1, 1, 1), "camel.off", ("animal", 2, 1, 1, 1)),
    "bull-camel": ("bull.off", ("animal", 0, -1, 1, 1), "camel.off", ("animal", 2, 1, 1, 1)),
    "homer-man": ("homer.off", ("figure", 1, 1, 0), "man.off", ("figure", 2, 1, 0)),
    "triceratops-diplodocus": ("triceratops.off", ("animal", 0, 1, 1, 1), "diplodocus.off", ("animal", 0, 1, 1, 1)),
    "cow-triceratops": ("cow.off", ("animal", 0, 1, 1, 1), "triceratops.off", ("animal", 0, 1, 1, 1)),
    "camel-diplodocus": ("camel.off", ("animal", 2, 1, 1, 1), "diplodocus.off", ("animal", 0, 1, 1, 1)),
    # The 50k-face pair of the timing target, eight landmarks.
    "armadillo-diplodocus": ("armadillo.off", ("animal8", 2, -1, 1, 1), "diplodocus.off", ("animal8", 0, 1, 1, 1)),
}


def pick(path, rule):
    if rule[0] == "animal8":
        return animal(path, *rule[1:])
    if rule[0] == "animal":
        return animal(path, *rule[1:])[:6]
    return figure(path, *rule[1:])


def main():
    data = pathlib.Path(sys.argv[1])
    for name, (a, ra, b, rb) in PAIRS.items():
        la, lb = pick(data / a, ra), pick(data / b, rb)
        with open(HERE / (name + ".txt"), "w") as f:
            f.write("# %s -> %s: written by make_landmarks.py (its docstring gives the rule)\n" % (a, b))
            names = ["head", "tail", "front-left foot", "front-right foot", "back-left foot", "back-right foot", "top",
                     "top of the back half"]
            if ra[0] == "figure":
                names = ["head", "top-left", "top-right", "bottom-left", "bottom-right"]
            for n, x, y in zip(names, la, lb):
                f.write("%d %d  # %s\n" % (x, y, n))


if __name__ == "__main__":
    main()
