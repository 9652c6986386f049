"""The walking examples' --animate: a GIF with one frame per 50 ms of the run, in which the stance leg,
the swing leg and the ground's patch have their own colours (read back with Pillow)."""
import os
import subprocess

import pytest

Image = pytest.importorskip("PIL.Image")

STANCE, SWING, PATCH, GRF_OK = (0x1F, 0x5F, 0xBF), (0xF2, 0x8E, 0x2B), (0x6F, 0xA8, 0xDC), (0x1A, 0x7F, 0x37)


def run(example, tmp_path):
    d = os.environ.get("PRIMER_EXAMPLES_DIR")
    if not d:
        pytest.skip("PRIMER_EXAMPLES_DIR is not set (ctest sets it)")
    out = subprocess.run([os.path.join(d, example), "--animate", str(tmp_path)], capture_output=True, text=True,
                         check=True).stdout
    return [l.split(": ", 1)[1] for l in out.splitlines() if l.startswith("animation: ")]


def colours(im, k):
    im.seek(k)
    return {c for _, c in im.convert("RGB").getcolors(1 << 20)}


def near(c, cs, tol=40):
    return any(sum(abs(a - b) for a, b in zip(c, x)) <= tol for x in cs)


def test_five_link_primer_animation(tmp_path):
    gifs = run("five_link_primer", tmp_path)
    assert [os.path.basename(g) for g in gifs] == ["five_link_primer_unprimed.gif", "five_link_primer_primed.gif"]
    primed = Image.open(gifs[1])
    assert primed.n_frames == pytest.approx(6.0 / 0.05, abs=2)  # the 6 s run at 20 frames per second
    assert Image.open(gifs[0]).n_frames < 30  # unprimed, it falls at about 1.06 s
    late = colours(primed, primed.n_frames - 5)  # on the patch
    for c in (STANCE, SWING, PATCH, GRF_OK):
        assert near(c, late), c


def test_walk_and_vlip_animations(tmp_path):
    gifs = run("three_link_walk", tmp_path)
    walk = Image.open(gifs[0])
    assert len(gifs) == 1 and walk.n_frames > 100
    assert near(STANCE, colours(walk, 50)) and not near(PATCH, colours(walk, 50))  # no patch on this ground
    gifs = run("vlip_primer", tmp_path)
    assert len(gifs) == 2
    im = Image.open(gifs[1])
    assert im.n_frames == pytest.approx(3.0 / 0.05, abs=2)
    assert near(STANCE, colours(im, 30))
