import numpy as np
import pytest

import mecanum_mrac as mm


def _png(path):
    from matplotlib.image import imread

    return (imread(path) * 255).round().astype(np.uint8)


def test_frames_equal_the_render_commands_pngs(cli, tmp_path):
    cli("render", "-s", "paper-slope", "--size", "160x96", "--fps", "10", "--end", "0.2", "--msaa", "1",
        "--backend", "vulkan", "-o", tmp_path / "f")
    frames = mm.render("paper-slope", [0.0, 0.1, 0.2], size=(160, 96), msaa=1, backend="vulkan")
    assert len(frames) == 3
    for k, frame in enumerate(frames):
        assert frame.dtype == np.uint8 and frame.shape == (96, 160, 4)
        assert np.all(frame[..., 3] == 255)
        png = _png(tmp_path / "f" / f"frame_{k:06d}.png")
        assert np.array_equal(frame[..., :3], png[..., :3]), f"frame {k}"
    # Something was drawn: the slope and sky are not one colour.
    assert len(np.unique(frames[0].reshape(-1, 4), axis=0)) > 50


def test_the_hud_and_a_second_robot_change_the_picture():
    plain, hud = mm.render("paper-slope", [0.5], size=(200, 120), msaa=1)[0], mm.render(
        "paper-slope", [0.5], size=(200, 120), msaa=1, hud=True)[0]
    assert np.count_nonzero(np.any(plain != hud, axis=2)) > 200
    both = mm.render("paper-slope", [0.5], size=(200, 120), msaa=1, compare=True)[0]
    assert np.count_nonzero(np.any(plain != both, axis=2)) > 50


def test_bad_times_and_options_name_the_field():
    with pytest.raises(mm.ParamError, match=r"times_s\[1\] = 0.1"):
        mm.render("paper-slope", [0.2, 0.1], size=(32, 32))
    with pytest.raises(mm.ParamError, match="msaa = 2"):
        mm.render("paper-slope", [0.0], msaa=2)
    with pytest.raises(mm.ParamError, match="camera"):
        mm.render("paper-slope", [0.0], camera="fisheye")


def test_video_writes_the_file_whole(tmp_path):
    out = tmp_path / "clip.gif"
    frames = mm.video("paper-slope", out, fps=10, end_s=0.3, size=(64, 48), msaa=1)
    assert frames == 4 and out.read_bytes()[:6] == b"GIF89a"


def test_no_runtime_directory_prints_no_error(tmp_path):
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k != "XDG_RUNTIME_DIR"}
    code = ("import os, mecanum_mrac as mm; f = mm.render('paper-slope', [0.0], size=(32, 24), msaa=1); "
            "d = os.environ['XDG_RUNTIME_DIR']; print(d, oct(os.stat(d).st_mode & 0o777), f[0].shape)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "error" not in done.stderr.lower(), done.stderr
    path, mode, shape = done.stdout.split(" ", 2)
    assert mode == "0o700" and shape.strip() == "(24, 32, 4)"
    assert not os.path.exists(path), "the private runtime directory is removed at exit"
