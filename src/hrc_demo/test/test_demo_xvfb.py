"""hrc_demo.xvfb: Xvfb chooses its display number itself, so servers started together differ."""
import os
import shutil
import subprocess
import tempfile
import threading

import pytest

from hrc_demo.xvfb import Xvfb, XvfbError, rviz_command, screenshot

needs_xvfb = pytest.mark.skipif(shutil.which("Xvfb") is None, reason="Xvfb not installed")


@needs_xvfb
def test_servers_started_at_once_get_distinct_displays(tmp_path):
    servers = [Xvfb("320x240") for _ in range(4)]
    errors = []

    def start(x):
        try:
            x.start()
        except XvfbError as e:
            errors.append(e)

    threads = [threading.Thread(target=start, args=(x,)) for x in servers]
    try:
        for t in threads:
            t.start()
        for t in threads:
            t.join(30)
        assert not errors
        displays = [x.display for x in servers]
        assert len(set(displays)) == 4, displays
        for x in servers:
            assert x.alive()
            n = x.display[1:]
            assert os.path.exists(f"/tmp/.X11-unix/X{n}")
            # the server answers: a screenshot of it is written and has its size
            shot = tmp_path / f"{n}.png"
            assert screenshot(x.display, shot)
            size = subprocess.run(["identify", "-format", "%wx%h", str(shot)],
                                  capture_output=True, text=True).stdout
            assert size == "320x240"
    finally:
        for x in servers:
            x.stop()
    assert not any(x.alive() for x in servers)


@needs_xvfb
def test_context_manager_and_env():
    with Xvfb("200x100") as x:
        env = x.env({"PATH": "/usr/bin"})
        assert env == {"PATH": "/usr/bin", "DISPLAY": x.display, "LIBGL_ALWAYS_SOFTWARE": "1"}
        proc = x.proc
    assert proc.poll() is not None


def test_bad_size_and_missing_program_are_named():
    with pytest.raises(ValueError, match="WIDTHxHEIGHT"):
        Xvfb("big")
    with pytest.raises(XvfbError, match="no-such-xvfb"):
        Xvfb(executable="no-such-xvfb").start()
    with pytest.raises(XvfbError, match="not started"):
        Xvfb().env()


def test_server_that_exits_early_gives_its_status(tmp_path):
    fake = tmp_path / "fake-xvfb"
    fake.write_text("#!/bin/sh\necho 'cannot open screen' >&2\nexit 3\n")
    fake.chmod(0o755)
    with pytest.raises(XvfbError, match=r"exited with 3.*cannot open screen"):
        Xvfb(executable=str(fake)).start()


def test_rviz_command():
    assert rviz_command("a.rviz")[-2:] == ["-d", "a.rviz"]
    assert "-d" not in rviz_command()


def test_read_rgb_takes_grey_and_rgba(tmp_path):
    import matplotlib.image as mpimg
    import numpy as np
    from hrc_demo.xvfb import read_rgb
    grey = np.zeros((4, 5))
    grey[1, 2] = 1.0
    mpimg.imsave(tmp_path / "g.png", grey, cmap="gray")
    rgba = np.zeros((4, 5, 4))
    rgba[..., 0] = rgba[..., 3] = 1.0
    mpimg.imsave(tmp_path / "c.png", rgba)
    g, c = read_rgb(tmp_path / "g.png"), read_rgb(tmp_path / "c.png")
    assert g.shape == c.shape == (4, 5, 3) and g.dtype == c.dtype == np.uint8
    assert g[1, 2].tolist() == [255, 255, 255] and g[0, 0].tolist() == [0, 0, 0]
    assert (c == [255, 0, 0]).all()


@needs_xvfb
def test_black_screen_is_saved_as_rgb(tmp_path):
    from hrc_demo.xvfb import read_rgb
    with Xvfb("64x48") as x:
        assert screenshot(x.display, tmp_path / "s.png")
    img = read_rgb(tmp_path / "s.png")
    assert img.shape == (48, 64, 3) and img.max() == 0


@needs_xvfb
def test_nothing_is_written_to_the_temp_folder(tmp_path, monkeypatch):
    def refuse(*a, **k):
        raise AssertionError("Xvfb wrote a temporary file")
    for name in ("TemporaryFile", "NamedTemporaryFile", "mkstemp", "mkdtemp"):
        monkeypatch.setattr(tempfile, name, refuse)
    fake = tmp_path / "fake-xvfb"
    fake.write_text("#!/bin/sh\necho 'no screen here' >&2\nexit 4\n")
    fake.chmod(0o755)
    with pytest.raises(XvfbError, match=r"exited with 4.*no screen here"):
        Xvfb(executable=str(fake)).start()
    with Xvfb("320x240") as x:
        assert x.display.startswith(":")
