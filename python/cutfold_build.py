"""cutfold's build backend (PEP 517), so that `pip install .` works with
nothing but Debian's packages and no network.

pip builds a package in an isolated environment into which it first installs
the backend's requirements from an index. A backend that lives in the
project itself and requires nothing (pyproject.toml: `requires = []`,
`backend-path = ["python"]`) needs no index. It builds the module and the
command with the project's own set-up script (scripts/setup.sh: the Debian
packages it needs, CMake, the two targets) and packs them into a wheel by
the wheel format's rules (PEP 427): the files, their `.dist-info` with
METADATA, WHEEL and RECORD, the command as a script.

The build folder is CUTFOLD_BUILD_DIR, else `build/` of the project (the
set-up script's, so an existing build is reused), unless that one was made
for another interpreter: then `build/python-<tag>/`.
"""
from __future__ import annotations

import base64
import hashlib
import os
import pathlib
import re
import subprocess
import sys
import sysconfig
import tomllib
import zipfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
TARGETS = ("cutfold_python", "cutfold_cli")


def _project() -> dict:
    with open(ROOT / "pyproject.toml", "rb") as f:
        project = tomllib.load(f)["project"]
    text = (ROOT / "CMakeLists.txt").read_text()
    version = re.search(r"project\(cutfold VERSION ([0-9.]+)", text)
    if not version:
        raise RuntimeError("cutfold: CMakeLists.txt names no project version")
    project["version"] = version.group(1)
    return project


def _tag() -> str:
    """The wheel's tag for this interpreter: cp311-cp311-linux_x86_64."""
    impl = f"cp{sys.version_info.major}{sys.version_info.minor}"
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{impl}-{impl}-{platform}"


def _ext_suffix() -> str:
    return sysconfig.get_config_var("EXT_SUFFIX")


def _cached_suffix(build: pathlib.Path) -> str | None:
    """The module suffix a configured build folder builds for (None: not configured)."""
    cache = build / "CMakeCache.txt"
    if not cache.exists():
        return None
    m = re.search(r"^PYTHON_MODULE_EXTENSION:[A-Z]+=(.*)$", cache.read_text(), re.M)
    return m.group(1) if m else ""


def _build_dir() -> pathlib.Path:
    if os.environ.get("CUTFOLD_BUILD_DIR"):
        return pathlib.Path(os.environ["CUTFOLD_BUILD_DIR"]).resolve()
    build = ROOT / "build"
    suffix = _cached_suffix(build)
    if suffix is None or suffix == _ext_suffix():
        return build
    return build / f"python-{_tag()}"


def _build() -> tuple[pathlib.Path, pathlib.Path]:
    """Builds the module and the command; returns their paths."""
    build = _build_dir()
    # The set-up script installs what is missing, configures (a new folder
    # for this interpreter, which CUTFOLD_PYTHON names) and builds.
    env = dict(os.environ, CUTFOLD_BUILD_DIR=str(build), CUTFOLD_PYTHON=getattr(sys, "_base_executable", sys.executable))
    subprocess.run(["bash", str(ROOT / "scripts" / "setup.sh"), *TARGETS], check=True, env=env, stdout=sys.stderr)
    module = build / "python" / f"cutfold{_ext_suffix()}"
    if not module.exists():
        built = sorted(p.name for p in (build / "python").glob("cutfold*.so"))
        raise RuntimeError(f"cutfold: {build} built {built or 'no module'}, not the {module.name} this interpreter "
                           f"({sys.executable}) imports; set CUTFOLD_BUILD_DIR to a new folder")
    return module, build / "cutfold"


def _metadata(project: dict) -> str:
    lines = ["Metadata-Version: 2.1", f"Name: {project['name']}", f"Version: {project['version']}",
             f"Summary: {project['description']}", f"Requires-Python: {project['requires-python']}"]
    lines += [f"License: {project['license']['text']}"] if "license" in project else []
    lines += [f"Requires-Dist: {d}" for d in project.get("dependencies", [])]
    return "\n".join(lines) + "\n"


def _dist(project: dict) -> str:
    return f"{project['name']}-{project['version']}"


def _write_wheel(wheel_directory: str, project: dict, files: dict[str, bytes], executables: set[str]) -> str:
    """Writes files (archive name -> contents) as a wheel; returns its name."""
    dist = _dist(project)
    info = f"{dist}.dist-info"
    files = dict(files)
    files[f"{info}/METADATA"] = _metadata(project).encode()
    files[f"{info}/WHEEL"] = (f"Wheel-Version: 1.0\nGenerator: cutfold_build\nRoot-Is-Purelib: false\n"
                              f"Tag: {_tag()}\n").encode()
    record = []
    for name, data in files.items():
        digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
        record.append(f"{name},sha256={digest},{len(data)}")
    record.append(f"{info}/RECORD,,")
    files[f"{info}/RECORD"] = ("\n".join(record) + "\n").encode()
    wheel = f"{dist}-{_tag()}.whl"
    with zipfile.ZipFile(pathlib.Path(wheel_directory) / wheel, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in files.items():
            entry = zipfile.ZipInfo(name, date_time=(2020, 1, 1, 0, 0, 0))
            entry.compress_type = zipfile.ZIP_DEFLATED
            entry.external_attr = (0o100755 if name in executables else 0o100644) << 16  # regular file, mode
            z.writestr(entry, data)
    return wheel


# ---- the PEP 517 and PEP 660 hooks ------------------------------------------

def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_editable(config_settings=None):
    return []


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    """The module (with its type stubs) and the command `cutfold`."""
    module, command = _build()
    project = _project()
    script = f"{_dist(project)}.data/scripts/cutfold"
    files = {module.name: module.read_bytes(), "cutfold.pyi": (ROOT / "python" / "cutfold.pyi").read_bytes(),
             script: command.read_bytes()}
    return _write_wheel(wheel_directory, project, files, {script})


def build_editable(wheel_directory, config_settings=None, metadata_directory=None):
    """A .pth that puts the build folder's module on the path: a rebuild
    (`cmake --build build`) is seen without reinstalling."""
    module, _ = _build()
    return _write_wheel(wheel_directory, _project(), {"cutfold_build_tree.pth": f"{module.parent}\n".encode()}, set())
