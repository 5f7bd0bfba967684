"""The Python module installed the two documented ways, then imported from a
folder of its own with nothing on PYTHONPATH:

  python_package.py pip SOURCE BUILD      `pip install SOURCE` into a fresh
                                          venv (--system-site-packages)
  python_package.py cmake SOURCE BUILD    `cmake --install BUILD --component
                                          python`, staged under DESTDIR

Each maps a small mesh with the installed module and checks its certificate
with the exact checker, and (pip) runs the installed command.
"""
import os
import pathlib
import subprocess
import sys
import sysconfig
import tempfile

USE = """
import sys, cutfold
expected = sys.argv[1]
assert cutfold.__file__.startswith(expected), (cutfold.__file__, expected)
V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
F = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
m = cutfold.texture(V, F)
assert m.certificate["bijective"], m.certificate
verdict = cutfold.certify(m.points, m.point_of_uv[m.fuv], m.uv, m.fuv)
assert verdict["injective"], verdict
print("ok", cutfold.__file__)
"""


def run(*args, **kw):
    r = subprocess.run(args, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"failed ({r.returncode}): {' '.join(map(str, args))}\n{r.stdout}\n{r.stderr}")
    return r.stdout


def clean_env(**extra):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env.update(extra)
    return env


def by_pip(source, build, tmp):
    venv = tmp / "venv"
    run(sys.executable, "-m", "venv", "--system-site-packages", str(venv))
    python = venv / "bin" / "python"
    # CUTFOLD_BUILD_DIR: the backend builds in (and so reuses) the tests' build.
    run(python, "-m", "pip", "install", "--no-input", str(source), cwd=tmp,
        env=clean_env(CUTFOLD_BUILD_DIR=str(build), PIP_NO_INDEX="1"))
    site = run(python, "-c", "import sysconfig; print(sysconfig.get_path('platlib'))").strip()
    elsewhere = tmp / "elsewhere"
    elsewhere.mkdir()
    print(run(python, "-c", USE, site, cwd=elsewhere, env=clean_env()))
    stubs = pathlib.Path(site) / "cutfold.pyi"
    assert stubs.exists(), f"no type stubs at {stubs}"
    version = run(venv / "bin" / "cutfold", "--version", cwd=elsewhere, env=clean_env())
    assert version.startswith("cutfold "), version
    run(python, "-m", "pip", "uninstall", "-y", "cutfold", env=clean_env())
    gone = subprocess.run([python, "-c", "import cutfold"], cwd=elsewhere, env=clean_env(), capture_output=True)
    assert gone.returncode != 0, "cutfold still imports after pip uninstall"


def by_cmake(source, build, tmp):
    stage = tmp / "stage"
    run("cmake", "--install", str(build), "--component", "python", env=clean_env(DESTDIR=str(stage)))
    cache = (build / "CMakeCache.txt").read_text()
    prefix = next(line.split("=", 1)[1] for line in cache.splitlines() if line.startswith("CMAKE_INSTALL_PREFIX:"))
    python = sys.executable  # the interpreter the build is for (ctest runs this with it)
    platlib = run(python, "-c", "import sysconfig; print(sysconfig.get_path('platlib'))").strip()
    if not pathlib.Path(platlib).is_relative_to(prefix):
        print(f"skipped: the interpreter's platlib {platlib} is not under the install prefix {prefix}")
        sys.exit(77)
    where = stage / pathlib.Path(platlib).relative_to("/")
    installed = sorted(p.name for p in where.glob("cutfold*"))
    expected = sorted([f"cutfold{sysconfig.get_config_var('EXT_SUFFIX')}", "cutfold.pyi"])
    assert installed == expected, f"{where} holds {installed}, not {expected}"
    elsewhere = tmp / "elsewhere"
    elsewhere.mkdir()
    print(run(python, "-c", f"import sys; sys.path.insert(0, {str(where)!r});" + USE, str(where),
              cwd=elsewhere, env=clean_env()))


def main():
    how, source, build = sys.argv[1], pathlib.Path(sys.argv[2]).resolve(), pathlib.Path(sys.argv[3]).resolve()
    with tempfile.TemporaryDirectory() as tmp:
        {"pip": by_pip, "cmake": by_cmake}[how](source, build, pathlib.Path(tmp))


if __name__ == "__main__":
    main()
