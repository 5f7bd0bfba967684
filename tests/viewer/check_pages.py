#!/usr/bin/env python3
"""The viewer pages in a real browser: cutfold's texture, patch, morph and
certify write their pages (--viewer), headless Chromium opens each from its
folder (file://, no server), and the test checks that each renders with no
console message and no error, that its screenshot is not blank, and what
the page's own state says after a scripted user step (?selftest): the morph
slider at 0.5 moves the vertices to the middle frame's positions (read
from the frame OBJ cutfold wrote), a certify fault zooms in when clicked,
the uv layout under the pointer highlights its face in the 3D view.

    check_pages.py CUTFOLD DATA_DIR [SCREENSHOT_DIR]

Exit 77 (skipped) when Chromium or three.js is not installed.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "benchmarks"))
import pngs  # noqa: E402  (the reports' PNG reader)

SKIP = 77


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


BROWSER_FLAGS = ["--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                 "--disable-gpu-sandbox", "--no-first-run", "--disable-extensions", "--window-size=1200,700",
                 "--virtual-time-budget=15000"]


def browse(browser, url, extra, profile):
    """Runs the browser on url; returns (stdout, console lines)."""
    cmd = [browser] + BROWSER_FLAGS + ["--user-data-dir=" + profile, "--enable-logging=stderr", "--v=0"] + extra + [url]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    console = [l for l in p.stderr.splitlines() if ":CONSOLE" in l]
    return p.stdout, console


def page_state(browser, url, profile):
    out, console = browse(browser, url, ["--dump-dom"], profile)
    m = re.search(r'<pre id="cutfold-state"[^>]*>(.*?)</pre>', out, re.S)
    if not m:
        raise AssertionError(url + ": no #cutfold-state in the rendered page")
    text = m.group(1).replace("&quot;", '"').replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&")
    return json.loads(text), console


def drawn_share(path, top=110):
    """The share of the picture below the header whose pixels are neither
    white nor the 3D view's background: what the views drew."""
    w, h, rows = pngs.read(path)
    background = {(255, 255, 255), (242, 242, 242)}
    pixels = [tuple(row[3 * x:3 * x + 3]) for row in rows[top:] for x in range(w)]
    return sum(1 for p in pixels if p not in background) / max(len(pixels), 1)


def run(cutfold, args, expect=0):
    p = subprocess.run([cutfold] + args, capture_output=True, text=True, timeout=600)
    if p.returncode != expect:
        raise AssertionError("cutfold %s: exit %d (expected %d)\n%s%s" % (" ".join(args), p.returncode, expect,
                                                                         p.stdout, p.stderr))
    return p.stdout


def frame_points(path, count):
    pts = []
    for line in open(path):
        if line.startswith("v "):
            pts.append([float(x) for x in line.split()[1:4]])
            if len(pts) == count:
                break
    return pts


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    cutfold, data = sys.argv[1], sys.argv[2]
    shots = sys.argv[3] if len(sys.argv) > 3 else None
    browser = chromium()
    if not browser:
        print("SKIP: no Chromium (Debian's chromium; scripts/setup.sh installs it when it can)")
        return SKIP
    work = tempfile.mkdtemp(prefix="cutfold-viewer-")
    try:
        out = os.path.join(work, "out")
        probe = subprocess.run([cutfold, "texture", "--out", os.path.join(work, "probe"), "--viewer",
                                "--picture-size", "64"], capture_output=True, text=True)
        if probe.returncode != 0 and "three.js" in probe.stderr:
            print("SKIP: " + probe.stderr.strip())
            return SKIP
        mesh = os.path.join(data, "elephant.off")
        run(cutfold, ["texture", mesh, "--out", out, "--viewer", "--picture-size", "64"])
        run(cutfold, ["texture", mesh, "--out", os.path.join(out, "sphere"), "--projection", "sphere", "--viewer",
                      "--picture-size", "64"])
        run(cutfold, ["patch", mesh, "--out", out, "--viewer", "--grid", "16", "--picture-size", "64"])
        run(cutfold, ["morph", os.path.join(data, "sphere.off"), os.path.join(data, "ellipsoid.off"), "--out", out,
                      "--viewer", "--frames", "3", "--picture-size", "64"])
        # certify refuses the sphere mapping of the elephant (exit 10) and writes its page
        run(cutfold, ["certify", os.path.join(out, "sphere", "elephant.obj"), "--viewer", "--out", out], expect=10)
        pages = {
            "texture": os.path.join(out, "elephant.html"),
            "projection": os.path.join(out, "sphere", "elephant.html"),
            "patch": os.path.join(out, "elephant.patch.html"),
            "morph": os.path.join(out, "sphere-ellipsoid.html"),
            "certify": os.path.join(out, "elephant.certify.html"),
        }
        failures = []
        profile = os.path.join(work, "profile")
        for what, path in pages.items():
            url = "file://" + path
            state, console = page_state(browser, url + "?selftest", profile)
            shot = os.path.join(work, what + ".png")
            _, console2 = browse(browser, url, ["--screenshot=" + shot], profile)
            share = drawn_share(shot)
            print("%-10s ready %s, errors %d, console lines %d, drawn %.1f%%, selftest %s"
                  % (what, state.get("ready"), len(state.get("errors", [])), len(console + console2), 100 * share,
                     json.dumps(state.get("selftest"))))
            if not state.get("ready"):
                failures.append(what + ": the page did not finish")
            if state.get("errors"):
                failures.append(what + ": errors " + repr(state["errors"][:3]))
            if console or console2:
                failures.append(what + ": console " + repr((console + console2)[:3]))
            if share < 0.05:
                failures.append(what + ": the screenshot is blank (%.2f%% drawn)" % (100 * share))
            if shots:
                os.makedirs(shots, exist_ok=True)
                shutil.copy(shot, os.path.join(shots, "viewer-" + what + ".png"))
            st = state.get("selftest") or {}
            if what in ("texture", "projection"):
                if not state.get("texture_loaded"):
                    failures.append(what + ": the texture image did not load")
                if st.get("hovered", -1) < 0 or not st.get("highlighted_3d"):
                    failures.append(what + ": hovering the uv layout highlighted nothing: " + json.dumps(st))
            if what == "certify":
                if state.get("faults", 0) <= 0:
                    failures.append("certify: no fault listed for a map certify refused")
                if st.get("zoomed_to") != 0 or not st.get("zoomed_in"):
                    failures.append("certify: clicking the first fault did not zoom to it: " + json.dumps(st))
            if what == "patch" and (st.get("patch_visible") is not False or st.get("object_visible") is not True):
                failures.append("patch: the patch toggle did not hide the patch alone: " + json.dumps(st))
            if what == "morph":
                if not st.get("largest_move", 0) > 0:
                    failures.append("morph: the slider at 0.5 moved no vertex")
                middle = frame_points(os.path.join(out, "sphere-ellipsoid.frame-1.obj"), 10)
                sample = state.get("sample", [])
                got = [sample[3 * i:3 * i + 3] for i in range(len(sample) // 3)]
                far = max((abs(a - b) for p, q in zip(got, middle) for a, b in zip(p, q)), default=1)
                if state.get("t") != 0.5 or len(got) < 10 or far > 1e-5:
                    failures.append("morph: at t = 0.5 the page's vertices are not the middle frame's (off by %g)" % far)
        for f in failures:
            print("FAIL: " + f)
        return 1 if failures else 0
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
