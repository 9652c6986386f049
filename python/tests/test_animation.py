"""The walking examples' --animate: a GIF with one frame per 50 ms of the run, in which the stance leg,
the swing leg and the ground's patch have their own colours (read back with Pillow), and the same
as an MP4 with --animate=mp4 (read back with ffprobe and ffmpeg)."""
import json
import os
import shutil
import subprocess

import pytest

Image = pytest.importorskip("PIL.Image")

STANCE, SWING, PATCH, GRF_OK = (0x1F, 0x5F, 0xBF), (0xF2, 0x8E, 0x2B), (0x6F, 0xA8, 0xDC), (0x1A, 0x7F, 0x37)


def run(example, tmp_path, flag="--animate"):
    d = os.environ.get("PRIMER_EXAMPLES_DIR")
    if not d:
        pytest.skip("PRIMER_EXAMPLES_DIR is not set (ctest sets it)")
    out = subprocess.run([os.path.join(d, example), flag, str(tmp_path)], capture_output=True, text=True,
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


@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="ffmpeg is not installed (tools/setup.sh installs it)")
def test_mp4_animation(tmp_path):
    """--animate=mp4: an H.264 video with the GIF's frames, 20 per second, in the same colours."""
    gifs = run("three_link_walk", tmp_path)
    mp4s = run("three_link_walk", tmp_path, "--animate=mp4")
    assert [os.path.basename(v) for v in mp4s] == ["three_link_walk.mp4"]
    assert not os.path.exists(tmp_path / "three_link_walk_frames")  # the PNG frames are removed
    probe = json.loads(subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-show_streams", "-of", "json", mp4s[0]],
                                      capture_output=True, text=True, check=True).stdout)["streams"][0]
    assert probe["codec_name"] == "h264" and probe["pix_fmt"] == "yuv420p"
    assert (probe["width"], probe["height"]) == (800, 420)
    assert probe["r_frame_rate"] == "20/1"
    assert int(probe["nb_read_frames"]) == Image.open(gifs[0]).n_frames
    still = tmp_path / "still.png"
    subprocess.run(["ffmpeg", "-loglevel", "error", "-y", "-i", mp4s[0], "-vf", r"select=eq(n\,50)", "-vframes", "1",
                    str(still)], check=True)
    assert near(STANCE, colours(Image.open(still), 0), tol=60)
    with pytest.raises(subprocess.CalledProcessError):
        run("three_link_walk", tmp_path, "--animate=avi")
