"""The 3D HTML viewer (include/primer/viewer/html_viewer.hpp): `five_link_primer --animate=html` (and
`dart_harpy_walk --animate=html`, the spatial biped in DART) writes one
self-contained file with the unprimed and primed runs side by side; headless Chromium (Debian's chromium,
software WebGL) loads it from file:// with the network unreachable, at #t=0.5 and #t=2.5 (the fragment sets the
time slider through its input event), takes a screenshot and dumps the DOM. The page's <pre id="state"> says
which frame each view shows and where the stance foot is on the screen; the screenshot (read with Pillow) must
show the stance and swing legs in both halves, the GRF arrow inside its cone, and under the primed robot's foot
the good ground at 0.5 s and the low-friction patch at 2.5 s. primer.write_viewer does the same for walks run
from Python. About 12 s, most of it the example's run and Chromium's start."""
import html
import json
import os
import re
import shutil
import subprocess

import pytest

Image = pytest.importorskip("PIL.Image")

STANCE, SWING, BODY = (0x1F, 0x5F, 0xBF), (0xF2, 0x8E, 0x2B), (0x33, 0x33, 0x33)
GRF_IN, PATCH, GROUND, GROUND_ALT = (0x1A, 0x7F, 0x37), (0x6F, 0xA8, 0xDC), (0x8C, 0x6D, 0x46), (0x7D, 0x61, 0x40)
WIDTH, HEIGHT = 1200, 560
# The only "http" in the file: three.js's XHTML namespace (an identifier, never fetched) and a paper cited in a
# shader's comment.
KNOWN_HTTP = ('"http://www.w3.org/1999/xhtml"', "// source: https://graphics.stanford.edu/papers/envmap/envmap.pdf")


def chromium():
    exe = shutil.which("chromium")
    if exe is None:
        pytest.skip("chromium is not installed (tools/setup.sh installs it)")
    return exe


def example_html(tmp_path):
    d = os.environ.get("PRIMER_EXAMPLES_DIR")
    if not d:
        pytest.skip("PRIMER_EXAMPLES_DIR is not set (ctest sets it)")
    out = subprocess.run([os.path.join(d, "five_link_primer"), "--animate=html", str(tmp_path)], capture_output=True,
                         text=True, check=True).stdout
    files = [l.split(": ", 1)[1] for l in out.splitlines() if l.startswith("animation: ")]
    assert [os.path.basename(f) for f in files] == ["five_link_primer.html"]
    return files[0]


def load(exe, page, times, tmp_path):
    """Screenshots and <pre id=state> of the page at each time, the Chromium runs in parallel."""
    runs = []
    for t in times:
        png = tmp_path / f"viewer_{t}.png"
        cmd = [exe, "--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
               "--ignore-gpu-blocklist", "--hide-scrollbars", "--host-resolver-rules=MAP * ~NOTFOUND",
               f"--user-data-dir={tmp_path / f'profile_{t}'}", f"--window-size={WIDTH},{HEIGHT}", "--dump-dom",
               f"--screenshot={png}", f"file://{os.path.abspath(page)}#t={t}"]
        runs.append((png, subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)))
    out = []
    for png, p in runs:
        dom, _ = p.communicate(timeout=60)
        assert p.returncode == 0
        m = re.search(r'<pre id="state">(.*?)</pre>', dom, re.S)
        assert m, "no state in the page"
        out.append((json.loads(html.unescape(m.group(1))), Image.open(png).convert("RGB")))
    return out


def count(im, colour, box=None, tol=30):
    """Pixels within tol (summed over the channels) of the colour, in the box (left, top, right, bottom)."""
    region = im.crop(box) if box else im
    return sum(n for n, c in region.getcolors(1 << 22) if sum(abs(a - b) for a, b in zip(c, colour)) <= tol)


def test_five_link_primer_viewer(tmp_path):
    exe = chromium()
    page = example_html(tmp_path)
    text = open(page, encoding="utf-8").read()
    assert "REVISION" in text and "const DATA = " in text  # three.js and the runs, inlined
    assert "<script src" not in text and "<link" not in text
    stripped = text
    for known in KNOWN_HTTP:
        stripped = stripped.replace(known, "")
    assert "http" not in stripped, "the viewer refers to the network"

    (early, im_early), (late, im_late) = load(exe, page, (0.5, 2.5), tmp_path)
    for state, t in ((early, 0.5), (late, 2.5)):
        assert state["rendered"] and state["webgl"], state
        assert state["t"] == state["slider"] == t  # the fragment went through the slider
        assert [r["name"] for r in state["runs"]] == ["five-link, unprimed", "five-link, primed"]
    unprimed, primed = late["runs"]
    assert unprimed["frame"] == unprimed["frames"] - 1 and unprimed["t"] < 1.1  # it fell at 1.06 s
    for state, t in ((early, 0.5), (late, 2.5)):
        assert abs(state["runs"][1]["t"] - t) <= 0.026  # the frame nearest the slider (20 per second)
        assert state["runs"][1]["frame"] == pytest.approx(t / 0.05, abs=1)
    assert not early["runs"][1]["patch"] and late["runs"][1]["patch"]

    half = WIDTH // 2
    for im in (im_early, im_late):
        assert im.size == (WIDTH, HEIGHT)
        white = count(im, (255, 255, 255), (0, 0, WIDTH, HEIGHT - 50), tol=6)
        assert white < 0.9 * WIDTH * (HEIGHT - 50)  # WebGL drew the scene (no three.js: a white page)
        for box in ((0, 0, half, HEIGHT), (half, 0, WIDTH, HEIGHT)):
            for colour in (STANCE, SWING, BODY):
                assert count(im, colour, box) > 300, (colour, box)
        assert count(im, GRF_IN, (half, 0, WIDTH, HEIGHT)) > 20  # inside the cone, primed

    def under_foot(state, im):
        h = HEIGHT - 44  # the views' height above the bar
        dx, dy = state["runs"][1]["foot"]  # from the primed view's centre, in half view-heights
        x, y = round(1.5 * half + dx * h / 2), round((1 - dy) * h / 2)
        assert half < x < WIDTH and 0 < y < h
        box = (x - 25, y + 8, x + 25, y + 28)  # the ground just in front of the foot
        return count(im, PATCH, box), count(im, GROUND, box) + count(im, GROUND_ALT, box)

    patch, ground = under_foot(early, im_early)
    assert patch == 0 and ground > 300, (patch, ground)
    patch, ground = under_foot(late, im_late)
    assert patch > 300 and ground == 0, (patch, ground)


def test_write_viewer_from_python(tmp_path, monkeypatch):
    """primer.write_viewer: a walk run from Python, one file; without three.js an error naming the package."""
    primer = pytest.importorskip("primer")
    cfg = primer.FiveLinkScenario()
    cfg.t_end = 1.5
    walk = cfg.run()
    page = tmp_path / "walk.html"
    primer.write_viewer(str(page), primer.five_link_biped(), [("primed", walk)], title="five-link from Python")
    text = page.read_text(encoding="utf-8")
    data = json.loads(re.search(r"const DATA = (.*?);\n</script>", text, re.S).group(1))
    assert data["title"] == "five-link from Python" and [r["name"] for r in data["runs"]] == ["primed"]
    frames = data["runs"][0]["frames"]
    assert len(frames) == pytest.approx(1.5 / 0.05, abs=2) and frames[-1]["patch"] and not frames[0]["patch"]
    assert len(frames[0]["stance"]) == 1 and len(frames[0]["swing"]) == 1  # the five-link figure
    monkeypatch.setenv("PRIMER_THREE_JS", str(tmp_path / "missing.js"))
    with pytest.raises(RuntimeError, match="libjs-three"):
        primer.write_viewer(str(tmp_path / "none.html"), primer.five_link_biped(), [("primed", walk)])


def test_harpy_dart_viewer(tmp_path):
    """dart_harpy_walk --animate=html: Harpy in DART (the spatial figure: legs with their rods, torso, thrusters)
    across the μ 0.3 patch and off the μ 0.2 one, side by side; at 2 s both walk on good ground, at 6 s the first
    is on the patch still walking and the second's run ended when it slid off (4.75 s)."""
    exe = chromium()
    d = os.environ.get("PRIMER_EXAMPLES_DIR")
    if not d:
        pytest.skip("PRIMER_EXAMPLES_DIR is not set (ctest sets it)")
    binary = os.path.join(d, "dart_harpy_walk")
    if not os.path.exists(binary):
        pytest.skip("built without the DART component")
    out = subprocess.run([binary, "--animate=html", str(tmp_path)], capture_output=True, text=True, check=True).stdout
    files = [l.split(": ", 1)[1] for l in out.splitlines() if l.startswith("animation: ")]
    assert [os.path.basename(f) for f in files] == ["dart_harpy_walk.html"]
    (early, im_early), (late, im_late) = load(exe, files[0], (2.0, 6.0), tmp_path)
    for state, t in ((early, 2.0), (late, 6.0)):
        assert state["rendered"] and state["webgl"], state
        assert state["t"] == state["slider"] == t
        assert [r["name"] for r in state["runs"]] == ["Harpy in DART, patch mu 0.3", "Harpy in DART, patch mu 0.2"]
    across, off = late["runs"]
    assert across["frame"] < across["frames"] - 1 and abs(across["t"] - 6.0) <= 0.026 and across["patch"]
    assert off["frame"] == off["frames"] - 1 and 4.0 < off["t"] < 5.0
    assert not early["runs"][0]["patch"] and not early["runs"][1]["patch"]
    half = WIDTH // 2
    for box in ((0, 0, half, HEIGHT), (half, 0, WIDTH, HEIGHT)):
        for colour in (STANCE, SWING, BODY):
            assert count(im_early, colour, box) > 150, (colour, box)
