"""An X server with no screen (Xvfb) for rviz and screenshots, its display number chosen by Xvfb
itself.

Xvfb is started with `-displayfd FD`: it takes the first display number whose lock it can create
(an exclusive create, so two servers starting at the same moment never get the same number) and
writes that number to FD once it accepts connections. Picking a number by looking for lock files
first and starting Xvfb on it afterwards races with any other X server starting meanwhile.

No ROS here: the headless_rviz node, the figure scripts and the tests use the same class.
"""
import os
import select
import collections
import subprocess
import threading
import time


class XvfbError(RuntimeError):
    """Xvfb did not start; the message has its exit status and the end of its output."""


class Xvfb:
    """`with Xvfb("1280x800") as x: ... x.display ...` or start() / stop()."""

    def __init__(self, size="1280x800", depth=24, timeout=20.0, executable="Xvfb"):
        w, _, h = str(size).partition("x")
        if not (w.isdigit() and h.isdigit() and int(w) > 0 and int(h) > 0):
            raise ValueError(f"Xvfb size must be WIDTHxHEIGHT in pixels, got {size!r}")
        self.size, self.depth, self.timeout, self.executable = f"{w}x{h}", int(depth), timeout, executable
        self.proc = None
        self.display = None
        self._log = None
        self._reader = None

    def command(self, fd):
        return [self.executable, "-displayfd", str(fd), "-screen", "0", f"{self.size}x{self.depth}",
                "-nolisten", "tcp"]

    def start(self):
        """Start the server; returns its display (":N") once it accepts connections."""
        read_fd, write_fd = os.pipe()
        # its last lines kept in memory for the error message: nothing written to disk
        self._log = collections.deque(maxlen=20)
        try:
            self.proc = subprocess.Popen(self.command(write_fd), pass_fds=(write_fd,),
                                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        except OSError as e:
            os.close(read_fd)
            os.close(write_fd)
            raise XvfbError(f"cannot run {self.executable!r}: {e} (Debian package xvfb)") from e
        os.close(write_fd)  # Xvfb holds the only write end: its exit ends the pipe
        self._reader = threading.Thread(target=self._keep_output, args=(self.proc.stderr, self._log),
                                        daemon=True)
        self._reader.start()
        try:
            number = self._read_number(read_fd)
        finally:
            os.close(read_fd)
        if number is None:
            why = self._failure()
            self.stop()
            raise XvfbError(why)
        self.display = f":{number}"
        return self.display

    def _read_number(self, fd):
        deadline = time.monotonic() + self.timeout
        data = b""
        while not data.endswith(b"\n"):
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            ready, _, _ = select.select([fd], [], [], left)
            if not ready:
                return None
            chunk = os.read(fd, 64)
            if not chunk:          # Xvfb exited before it was ready
                return None
            data += chunk
        text = data.decode(errors="replace").strip()
        return int(text) if text.isdigit() else None

    def _failure(self):
        try:
            self.proc.wait(timeout=1)   # the pipe closes a moment before the exit is reaped
        except subprocess.TimeoutExpired:
            pass
        if self._reader is not None:
            self._reader.join(timeout=1)
        tail = " | ".join(list(self._log or ())[-5:])
        if self.proc.poll() is None:
            return f"Xvfb gave no display number within {self.timeout:.0f} s; its output: {tail or '(none)'}"
        return f"Xvfb exited with {self.proc.returncode} before it was ready; its output: {tail or '(none)'}"

    @staticmethod
    def _keep_output(stream, lines):
        for raw in iter(stream.readline, b""):
            text = raw.decode(errors="replace").strip()
            if text:
                lines.append(text)
        stream.close()

    def env(self, base=None):
        """An environment for a GL program on this display (software GL: no GPU under Xvfb)."""
        if self.display is None:
            raise XvfbError("Xvfb not started")
        return dict(os.environ if base is None else base, DISPLAY=self.display,
                    LIBGL_ALWAYS_SOFTWARE="1")

    def alive(self):
        return self.proc is not None and self.proc.poll() is None

    def stop(self):
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._log = None

    def __enter__(self):
        self.start()
        return self

    def __exit__(self, *exc):
        self.stop()


def screenshot(display, path, timeout=20.0):
    """The whole screen of `display` as a PNG at `path` (ImageMagick `import`); returns True
    when the file was written. Always 8-bit RGB (PNG24): left to itself `import` writes an
    all-black screen, rviz not drawn yet, as a one-channel grey PNG."""
    path = str(path)
    try:
        r = subprocess.run(["import", "-display", display, "-window", "root", f"PNG24:{path}"],
                           capture_output=True, timeout=timeout)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return r.returncode == 0 and os.path.exists(path)


def read_rgb(path):
    """A PNG as a height x width x 3 uint8 array, whatever its channels (grey, RGB, RGBA)."""
    import matplotlib.image as mpimg
    import numpy as np
    img = mpimg.imread(str(path))
    if img.dtype != np.uint8:
        img = np.round(img * 255).astype(np.uint8)
    if img.ndim == 2:
        img = np.stack([img] * 3, axis=-1)
    return img[:, :, :3]


def rviz_command(config=None):
    """rviz's command line as headless_rviz runs it (software GL copes without these two)."""
    return ["rviz", "--disable-anti-aliasing", "--no-stereo"] + (["-d", str(config)] if config else [])
