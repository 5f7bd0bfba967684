"""The Python module: the same map as the command, cutfold's errors as
exception classes, NumPy inputs checked, the exact verdict on a flipped map,
the GIL released during a map, and the example script."""
import os
import subprocess
import sys
import tempfile
import threading

import numpy as np
import pytest

import cutfold

DATA = os.environ["CUTFOLD_DATA_DIR"]
CLI = os.environ["CUTFOLD_CLI"]
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def mesh(name):
    return os.path.join(DATA, name)


def obj_map(path):
    vt, ft = [], []
    with open(path) as f:
        for line in f:
            p = line.split()
            if not p:
                continue
            if p[0] == "vt":
                vt.append([float(p[1]), float(p[2])])
            elif p[0] == "f":
                ft.append([int(c.split("/")[1]) - 1 for c in p[1:]])
    return np.array(vt), np.array(ft)


@pytest.mark.parametrize("name,drawing", [("elk.off", "tutte"), ("cube.off", "optimized"), ("sphere.off", "schnyder")])
def test_the_same_uv_as_the_command(name, drawing):
    V, F = cutfold.load(mesh(name))
    assert V.dtype == np.float64 and V.shape[1] == 3 and F.dtype == np.int64 and F.shape[1] == 3
    m = cutfold.texture(V, F, drawing=drawing)
    assert m.certificate["bijective"] is True
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([CLI, "texture", mesh(name), "--out", d, "--drawing", drawing, "--picture-size", "64"],
                       check=True, capture_output=True)
        uv, ft = obj_map(os.path.join(d, os.path.splitext(name)[0] + ".obj"))
    assert np.array_equal(m.uv, uv), "identical doubles, row for row"
    assert np.array_equal(m.fuv, ft)
    assert m.vertex_of_uv.shape == (len(m.uv),)
    used = m.vertex_of_uv >= 0
    assert np.array_equal(m.points[m.point_of_uv[used]], V[m.vertex_of_uv[used]])
    assert cutfold.quality(m)["l2_stretch"] == m.certificate["quality"]["l2_stretch"]


def test_errors_are_exception_classes():
    V, F = cutfold.load(mesh("cube.off"))
    with pytest.raises(cutfold.BadIndexError) as e:
        cutfold.texture(V, F + len(V))
    assert isinstance(e.value, cutfold.Error) and e.value.kind == "bad-index" and "face 0" in str(e.value)
    nan = V.copy()
    nan[3, 1] = np.nan
    with pytest.raises(cutfold.NonFiniteError):
        cutfold.texture(nan, F)
    with pytest.raises(cutfold.NotManifoldError):
        cutfold.texture(np.vstack([V, [[9.0, 9.0, 9.0]]]), np.vstack([F, [[F[0][0], F[0][1], len(V)]]]))
    with pytest.raises(cutfold.EmptyError):
        cutfold.texture(V, np.zeros((0, 3), dtype=np.int64))
    with pytest.raises(cutfold.IoError):
        cutfold.load("/nonexistent/cutfold.off")
    with tempfile.NamedTemporaryFile("w", suffix=".off", delete=False) as f:
        f.write("OFF\n3 1 0\n0 0 0\n1 0 0\nnot-a-number 1 0\n3 0 1 2\n")
    with pytest.raises(cutfold.ParseError):
        cutfold.load(f.name)
    os.unlink(f.name)
    with pytest.raises(TypeError):
        cutfold.texture(V.astype(str), F)
    with pytest.raises(TypeError):
        cutfold.texture(V, F.astype(np.float64))
    with pytest.raises(ValueError):
        cutfold.texture(V[:, :2], F)
    with pytest.raises(ValueError):
        cutfold.texture(V, F, drawing="no-such-drawing")
    assert issubclass(cutfold.UnsupportedError, cutfold.Error)


def test_certify_refuses_a_flipped_map():
    V, F = cutfold.load(mesh("elk.off"))
    m = cutfold.texture(V, F, drawing="tutte")
    FV = m.point_of_uv[m.fuv]
    good = cutfold.certify(m.points, FV, m.uv, m.fuv)
    assert good["injective"] and good["flipped"] == 0
    flipped = m.fuv.copy()
    flipped[10, [1, 2]] = flipped[10, [2, 1]]
    bad = cutfold.certify(m.points, FV, m.uv, flipped)
    assert not bad["injective"] and bad["flipped"] >= 1


def test_a_map_releases_the_gil():
    V, F = cutfold.load(mesh("bunny00.off"))
    count = [0]
    done = threading.Event()

    def spin():
        while not done.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    before = count[0]
    cutfold.texture(V, F, drawing="tutte")
    during = count[0] - before
    done.set()
    t.join()
    assert during > 10000, "another Python thread ran while the map was computed"


def test_the_example_script_runs():
    with tempfile.TemporaryDirectory() as d:
        r = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "uv_layout.py"), mesh("cube.off"),
                            os.path.join(d, "uv.png"), "--drawing", "tutte"],
                           capture_output=True, text=True, env=dict(os.environ))
    assert r.returncode == 0, r.stderr
    assert "certified bijective: True" in r.stdout


def obj_vertices(path):
    with open(path) as f:
        return np.array([[float(x) for x in line.split()[1:4]] for line in f if line.startswith("v ")])


def test_patch_places_the_net_through_the_map_as_the_command_does():
    V, F = cutfold.load(mesh("elk.off"))
    n = 12
    p = cutfold.patch(V, F, grid=n, surface="bspline")
    assert p.grid == n and p.net.shape == (n * n, 3) and p.net_face.shape == (n * n,)
    assert p.map.certificate["bijective"] is True
    # Checked here with NumPy alone: each grid point is its face's
    # barycentric combination in uv, and its net point the same combination
    # of the face's surface points.
    corners = p.map.fuv[p.net_face]
    uv = np.einsum("ik,ikj->ij", p.net_bary, p.map.uv[corners])
    i, j = np.arange(n * n) % n, np.arange(n * n) // n
    assert np.allclose(uv, np.stack([i / (n - 1), j / (n - 1)], axis=1), atol=1e-12)
    xyz = np.einsum("ik,ikj->ij", p.net_bary, p.map.points[p.map.point_of_uv[corners]])
    assert np.allclose(xyz, p.net, atol=1e-9 * np.ptp(V, axis=0).max())
    assert (p.net_bary >= -1e-15).all()
    R = 3 * (n - 1) + 1
    assert p.points.shape == (R * R, 3) and p.normals.shape == (R * R, 3) and p.faces.shape == (2 * (R - 1) ** 2, 3)
    assert np.allclose(np.linalg.norm(p.normals, axis=1), 1)
    assert 0 < p.report["hausdorff_over_diagonal"]["two_sided"] < 0.5
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([CLI, "patch", mesh("elk.off"), "--out", d, "--grid", str(n), "--surface", "bspline",
                        "--picture-size", "64"], check=True, capture_output=True)
        assert np.array_equal(obj_vertices(os.path.join(d, "elk.patch-net.obj")), p.net), "the command's net, bit for bit"
    with pytest.raises(cutfold.UnsupportedError):
        cutfold.patch(V, F, grid=2)
    with pytest.raises(cutfold.UnsupportedError):
        cutfold.patch(V, F, drawing="fpp")
    with pytest.raises(ValueError):
        cutfold.patch(V, F, surface="nurbs")


def test_morph_gives_one_connectivity_on_both_surfaces_and_a_correspondence_the_command_verifies():
    VA, FA = cutfold.load(mesh("elk.off"))
    VB, FB = cutfold.load(mesh("sphere.off"))
    m = cutfold.morph(VA, FA, VB, FB, frames=4, normals="linear")
    P = len(m.uv)
    assert m.on_a.shape == (P, 3) and m.on_b.shape == (P, 3) and m.triangles.max() < P
    assert len(m.frames) == 4
    assert np.array_equal(m.frames[0][0], m.on_a) and np.array_equal(m.frames[-1][0], m.on_b)
    assert m.report["correspondence"]["holds"] is True
    for on, face, bary, mp in ((m.on_a, m.face_a, m.bary_a, m.a), (m.on_b, m.face_b, m.bary_b, m.b)):
        corners = mp.fuv[face]
        assert np.allclose(np.einsum("ik,ikj->ij", bary, mp.uv[corners]), m.uv, atol=1e-9)
        xyz = np.einsum("ik,ikj->ij", bary, mp.points[mp.point_of_uv[corners]])
        assert np.allclose(xyz, on, atol=1e-9)
    # The refinement's triangles are positive in the square (doubles here;
    # the exact check is the command's).
    t = m.uv[m.triangles]
    area = (t[:, 1, 0] - t[:, 0, 0]) * (t[:, 2, 1] - t[:, 0, 1]) - (t[:, 2, 0] - t[:, 0, 0]) * (t[:, 1, 1] - t[:, 0, 1])
    assert (area > -1e-15).all() and abs(area.sum() / 2 - 1) < 1e-9
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "elk-sphere.correspondence")
        m.write_correspondence(path)
        r = subprocess.run([CLI, "verify-correspondence", mesh("elk.off"), mesh("sphere.off"), path],
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + r.stderr
        with open(path) as f:
            lines = f.readlines()
        k = next(i for i, line in enumerate(lines) if line.startswith("r ") and line.split()[2] != line.split()[3])
        field = lines[k].split()
        field[2], field[3] = field[3], field[2]  # swap two barycentric coordinates of one vertex
        lines[k] = " ".join(field) + "\n"
        with open(path, "w") as f:
            f.writelines(lines)
        r = subprocess.run([CLI, "verify-correspondence", mesh("elk.off"), mesh("sphere.off"), path],
                           capture_output=True, text=True)
        assert r.returncode != 0
    with pytest.raises(cutfold.UnsupportedError):
        cutfold.morph(VA, FA, VB, FB, frames=1)
    with pytest.raises(ValueError):
        cutfold.morph(VA, FA, VB, FB, normals="spherical")


def test_quality_of_any_tools_map():
    V, F = cutfold.load(mesh("elk.off"))
    m = cutfold.texture(V, F)
    FV = m.point_of_uv[m.fuv]
    q = cutfold.quality(m.points, FV, m.uv, m.fuv)
    assert q["l2_stretch"] == m.certificate["quality"]["l2_stretch"]
    assert q["starved_faces"] == m.certificate["quality"]["starved_faces"]
    # Stretching u by 3 (still bijective) moves the map away from isometric.
    stretched = m.uv * np.array([3.0, 1.0])
    assert cutfold.quality(m.points, FV, stretched, m.fuv)["l2_stretch"] > 1.2 * q["l2_stretch"]
    with pytest.raises(ValueError):
        cutfold.quality(m.points, FV, m.uv[:, :1], m.fuv)
    with pytest.raises(cutfold.BadIndexError):
        cutfold.quality(m.points, FV, m.uv, m.fuv + len(m.uv))


def test_the_transfer_example_runs_and_its_correspondence_verifies():
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "t.obj")
        r = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "transfer.py"), mesh("sphere.off"),
                            mesh("elk.off"), out, "--drawing", "tutte"], capture_output=True, text=True, env=dict(os.environ))
        assert r.returncode == 0, r.stderr
        assert "correspondence holds" in r.stdout
        v = [line for line in open(out) if line.startswith("v ")]
        assert len(v) > 0 and all(len(line.split()) == 7 for line in v)
        r = subprocess.run([CLI, "verify-correspondence", mesh("sphere.off"), mesh("elk.off"), os.path.join(d, "t.correspondence")],
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + r.stderr


def test_composed_iterations_lower_the_composed_stretch_and_zero_turns_them_off():
    VA, FA = cutfold.load(mesh("sphere.off"))
    VB, FB = cutfold.load(mesh("ellipsoid.off"))
    pairs = np.array([[int(np.argmax(VA[:, 0])), int(np.argmax(VB[:, 0]))],
                      [int(np.argmin(VA[:, 0])), int(np.argmin(VB[:, 0]))],
                      [int(np.argmax(VA[:, 2])), int(np.argmax(VB[:, 2]))]], dtype=np.int64)
    off = cutfold.morph(VA, FA, VB, FB, frames=2, landmarks=pairs, composed_iterations=0)
    on = cutfold.morph(VA, FA, VB, FB, frames=2, landmarks=pairs)
    assert off.report["composed_map"]["optimization"] == {"ran": False}
    opt = on.report["composed_map"]["optimization"]
    assert opt["ran"] is True
    assert opt["sampled_energy_after"] <= opt["sampled_energy_before"]
    assert on.report["composed_map"]["l2_stretch"] <= off.report["composed_map"]["l2_stretch"] * 1.0001
    assert on.report["seams"]["open_edges_per_frame"] == 0
    assert on.report["landmarks"]["error_over_diagonal_of_b"] == 0
    assert on.report["correspondence"]["holds"] is True
    with pytest.raises(ValueError):
        cutfold.morph(VA, FA, VB, FB, composed_iterations=-1)


def test_seamless_morph_with_landmarks_gives_closed_frames_and_exact_landmarks():
    VA, FA = cutfold.load(mesh("sphere.off"))
    VB, FB = cutfold.load(mesh("ellipsoid.off"))
    # Four pairs: the extremities along x and y of each.
    pairs = np.array([[int(np.argmax(VA[:, 0])), int(np.argmax(VB[:, 0]))],
                      [int(np.argmin(VA[:, 0])), int(np.argmin(VB[:, 0]))],
                      [int(np.argmax(VA[:, 1])), int(np.argmax(VB[:, 1]))],
                      [int(np.argmin(VA[:, 1])), int(np.argmin(VB[:, 1]))]], dtype=np.int64)
    m = cutfold.morph(VA, FA, VB, FB, frames=3, drawing="tutte", landmarks=pairs)
    seams = m.report["seams"]
    assert seams["seamless"] is True and seams["open_edges_per_frame"] == 0
    assert m.report["landmarks"]["error_over_diagonal_of_b"] == 0
    assert [list(p) for p in m.report["landmarks"]["pairs"][:4]] == pairs.tolist()
    # Every frame is closed: each edge of frame_triangles has two triangles.
    T = m.frame_triangles
    e = np.sort(np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]]), axis=1)
    _, count = np.unique(e, axis=0, return_counts=True)
    assert (count == 2).all()
    assert len(m.frames[0][0]) == T.max() + 1 < len(m.uv)
    with pytest.raises(cutfold.ParseError):
        cutfold.morph(VA, FA, VB, FB, landmarks=np.array([[0, 1], [0, 2]], dtype=np.int64))
    with pytest.raises(ValueError):
        cutfold.morph(VA, FA, VB, FB, seams="glued")


def test_paths_are_pathlike_nul_is_refused_and_io_errors_are_os_errors(tmp_path):
    import pathlib
    V, F = cutfold.load(pathlib.Path(mesh("cube.off")))
    assert V.shape == (8, 3)
    V2, _ = cutfold.load(mesh("cube.off").encode())
    assert (V2 == V).all()
    with pytest.raises(ValueError):
        cutfold.load("x\0y.off")
    assert issubclass(cutfold.IoError, OSError) and issubclass(cutfold.IoError, cutfold.Error)
    with pytest.raises(OSError):
        cutfold.load(tmp_path / "no-such-file.off")
    VA, FA = cutfold.load(mesh("sphere.off"))
    m = cutfold.morph(VA, FA, V, F, frames=2)
    target = tmp_path / "a.correspondence"
    m.write_correspondence(target)
    assert target.exists()
    with pytest.raises(ValueError):
        m.write_correspondence(str(tmp_path / "x\0y"))
    assert not (tmp_path / "x").exists()


def test_certify_of_no_faces_is_the_commands_verdict():
    # The command says `empty` (exit 5) for an OBJ without f lines; so does Python.
    with pytest.raises(cutfold.EmptyError):
        cutfold.certify(np.zeros((3, 3)), np.zeros((0, 3), dtype=np.int64), np.zeros((3, 2)),
                        np.zeros((0, 3), dtype=np.int64))


def python_blocks(path):
    import re
    with open(path) as f:
        return re.findall(r"```python\n(.*?)```", f.read(), re.S)


def test_the_documented_python_runs_as_pasted():
    # README.md's quick start from the project folder; docs/library.md's
    # listing from CGAL's meshes folder, as each says.
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    for doc, cwd in ((os.path.join(root, "README.md"), root),
                     (os.path.join(root, "docs", "library.md"), os.environ["CUTFOLD_DATA_DIR"])):
        blocks = python_blocks(doc)
        assert blocks, doc
        for code in blocks:
            code = code.replace('sys.path.insert(0, "build/python")',
                                'sys.path.insert(0, %r)' % os.path.dirname(cutfold.__file__))
            code = code.replace("build/cgal-data/data/meshes", os.environ["CUTFOLD_DATA_DIR"])
            r = subprocess.run([sys.executable, "-c", code], cwd=cwd, capture_output=True, text=True,
                               env=dict(os.environ, PYTHONPATH=os.path.dirname(cutfold.__file__)))
            assert r.returncode == 0, doc + ":\n" + r.stderr[-2000:]


def test_the_map_sits_on_the_input_mesh_or_names_each_faces_polygon(tmp_path):
    # cow: its chords are left alone by the corners, so the map's faces are
    # the input's, corner for corner, and certify judges (V, F, uv, fuv).
    V, F = cutfold.load(mesh("cow.off"))
    m = cutfold.texture(V, F)
    assert m.on_input_mesh and m.certificate["chords"]["split"] == 0 and m.certificate["chords"]["found"] > 0
    assert (m.vertex_of_uv[m.fuv] == F).all()
    assert (m.input_face == np.arange(len(F))).all()
    assert cutfold.certify(V, F, m.uv, m.fuv)["injective"]
    # elephant-with-holes: no four corners do it (over a hundred faces with
    # two edges on the surface's own boundary, each an ear no cut moves);
    # the chords are split, and NAME.faces.txt names each OBJ face's input
    # polygon, which holds its input vertices.
    r = subprocess.run([CLI, "texture", mesh("elephant-with-holes.off"), "--out", str(tmp_path), "--picture-size", "64"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "each face's input polygon is in" in r.stdout
    lines = (tmp_path / "elephant-with-holes.faces.txt").read_text().splitlines()
    assert lines[0] == "cutfold faces 1"
    body = [l for l in lines[1:] if not l.startswith("#")]
    assert body[0].startswith("faces ")
    polygon = [int(x) for x in body[1:]]
    faces = [[int(c.split("/")[0]) - 1 for c in l.split()[1:]]
             for l in (tmp_path / "elephant-with-holes.obj").read_text().splitlines() if l.startswith("f ")]
    Ve, Fe = cutfold.load(mesh("elephant-with-holes.off"))
    assert len(faces) == len(polygon) == int(body[0].split()[1]) > len(Fe)
    for f, p in zip(faces, polygon):
        for v in f:
            if v < len(Ve):  # an input vertex (midpoints come after them)
                assert v in Fe[p], (f, p)


def test_a_refined_disc_names_each_faces_input_polygon(tmp_path):
    # BTT's drawing refines the disc (every bend a vertex, on an edge or
    # across a face), so its faces are pieces of the input's; NAME.faces.txt
    # names each piece's input polygon, and every corner of the piece lies
    # in that triangle (barycentric coordinates, independent of the library).
    r = subprocess.run([CLI, "texture", mesh("mushroom.off"), "--drawing", "btt", "--out", str(tmp_path),
                        "--picture-size", "64"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    body = [l for l in (tmp_path / "mushroom.faces.txt").read_text().splitlines()[1:] if not l.startswith("#")]
    polygon = np.array([int(x) for x in body[1:]])
    obj = (tmp_path / "mushroom.obj").read_text().splitlines()
    P = np.array([[float(x) for x in l.split()[1:4]] for l in obj if l.startswith("v ")])
    faces = np.array([[int(c.split("/")[0]) - 1 for c in l.split()[1:]] for l in obj if l.startswith("f ")])
    V, F = cutfold.load(mesh("mushroom.off"))
    assert len(faces) == len(polygon) > len(F)
    worst = 0.0
    for f, p in zip(faces, polygon):
        a, b, c = V[F[p]]
        n = np.cross(b - a, c - a)
        for q in P[f]:
            # signed areas of the three sub-triangles over the whole: all >= 0 and summing to 1 inside
            w = [np.dot(np.cross(c - b, q - b), n), np.dot(np.cross(a - c, q - c), n), np.dot(np.cross(b - a, q - a), n)]
            w = np.array(w) / np.dot(n, n)
            off_plane = abs(np.dot(q - a, n)) / np.linalg.norm(n)
            worst = max(worst, -w.min(), abs(w.sum() - 1), off_plane / np.linalg.norm(b - a))
    assert worst < 1e-9, worst


def test_write_texture_writes_what_the_command_writes(tmp_path):
    # The files of `cutfold texture`, from arrays: the same map, vt for vt
    # and f for f as the command's from the file, into a path-like folder.
    V, F = cutfold.load(mesh("elk.off"))
    m = cutfold.write_texture(V, F, tmp_path / "py", name="elk", picture_size=64)
    for kind in ("obj", "mtl", "texture", "certificate", "picture", "drawing_picture", "glb"):
        assert os.path.exists(m.files[kind]), kind
    assert m.certificate["bijective"]
    r = subprocess.run([CLI, "texture", mesh("elk.off"), "--out", str(tmp_path / "cli"), "--picture-size", "64"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr

    def lines(path, prefix):
        return [l for l in open(path).read().splitlines() if l.startswith(prefix)]
    for prefix in ("v ", "vt ", "f "):
        assert lines(m.files["obj"], prefix) == lines(tmp_path / "cli" / "elk.obj", prefix), prefix
    with pytest.raises(ValueError):
        cutfold.write_texture(V, F, tmp_path / "bad", name="a/b")


def test_the_type_stubs_name_what_the_module_has():
    # python/cutfold.pyi, beside the built module: every public name of the
    # module and of its classes has a stub, nothing more, and each
    # function's parameters are the module's, in order (from pybind11's
    # signature line).
    import ast
    import re
    stub_path = os.path.join(os.path.dirname(cutfold.__file__), "cutfold.pyi")
    tree = ast.parse(open(stub_path).read())
    top, classes, params = set(), {}, {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            top.add(node.name)
            classes[node.name] = {n.target.id for n in node.body if isinstance(n, ast.AnnAssign)} | \
                                 {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        elif isinstance(node, ast.FunctionDef):
            top.add(node.name)
            params.setdefault(node.name, []).append([a.arg for a in node.args.args])
        elif isinstance(node, ast.AnnAssign):
            top.add(node.target.id)
    public = {n for n in dir(cutfold) if not n.startswith("_")} | {"__version__"}
    aliases = {"PathArg", "ArrayLike", "Floats", "Ints"}
    assert top - aliases == public, (sorted(public - top), sorted(top - aliases - public))
    for name in ("Map", "Patch", "Morph"):
        have = {a for a in dir(getattr(cutfold, name)) if not a.startswith("_")}
        assert classes[name] == have, (name, sorted(have ^ classes[name]))
    for name, overloads in params.items():
        doc = getattr(cutfold, name).__doc__
        found = [[p.split(":")[0].strip() for p in m.group(1).split(",") if p.strip()]
                 for m in re.finditer(r"^(?:\d+\. )?" + name + r"\((.*)\) ->", doc, re.M)]
        assert sorted(found) == sorted(overloads), (name, found, overloads)


def test_how_it_works_lists_every_proof():
    # docs/how-it-works.md's list of proofs/ names every note there, and
    # only notes that exist.
    import glob
    import re
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    text = open(os.path.join(root, "docs", "how-it-works.md")).read()
    listed = set(re.findall(r"^- `proofs/([a-z0-9_]+\.md)`", text, re.M))
    present = {os.path.basename(p) for p in glob.glob(os.path.join(root, "proofs", "*.md"))}
    assert listed == present, (sorted(present - listed), sorted(listed - present))


def test_certify_judges_an_atlas_gutter_exactly():
    # Two one-square charts; the second starts exactly 2 texels (at 1024)
    # after the first ends, then one ulp closer.
    def atlas(x):
        V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0], [3, 0, 0], [3, 1, 0], [2, 1, 0]], float)
        F = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])
        UV = np.array([[0.125, 0.125], [0.375, 0.125], [0.375, 0.375], [0.125, 0.375],
                       [x, 0.125], [x + 0.25, 0.125], [x + 0.25, 0.375], [x, 0.375]])
        return V, F, UV, F.copy()
    held = cutfold.certify(*atlas(0.375 + 2 / 1024), gutter=2, texture_size=1024)
    assert held["injective"] and held["gutter"]["held"] and held["gutter"]["closest_texels"] == 2.0
    inside = cutfold.certify(*atlas(np.nextafter(0.375 + 2 / 1024, 0)), gutter=2)
    assert inside["injective"] and not inside["gutter"]["held"] and inside["gutter"]["close_pairs"] > 0
    assert "gutter" not in cutfold.certify(*atlas(0.75))
    with pytest.raises(ValueError):
        cutfold.certify(*atlas(0.75), gutter=-1)


def test_certify_gutter_marks_the_close_charts_in_the_picture(tmp_path):
    # The two-chart atlas one ulp inside a 2-texel gutter: certify --gutter
    # --picture paints the close charts yellow; with a 1-texel gutter, held,
    # nothing is yellow.
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    sys.path.insert(0, os.path.join(root, "benchmarks"))
    import pngs
    x = float(np.nextafter(0.375 + 2 / 1024, 0))
    obj = tmp_path / "atlas.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 2 0 0\nv 3 0 0\nv 3 1 0\n"
                   "vt 0.125 0.125\nvt 0.375 0.125\nvt 0.375 0.375\n"
                   f"vt {x!r} 0.125\nvt {x + 0.25!r} 0.125\nvt {x + 0.25!r} 0.375\n"
                   "f 1/1 2/2 3/3\nf 4/4 5/5 6/6\n")

    def yellow(gutter):
        png = tmp_path / f"layout-{gutter}.png"
        r = subprocess.run([CLI, "certify", str(obj), "--gutter", str(gutter), "--picture", str(png)],
                           capture_output=True, text=True)
        _, _, rows = pngs.read(str(png))
        return r.returncode, sum(1 for row in rows for i in range(0, len(row), 3)
                                 if tuple(row[i:i + 3]) == (235, 205, 40))
    code, count = yellow(2)
    assert code == 11 and count > 1000
    code, count = yellow(1)
    assert code == 0 and count == 0
