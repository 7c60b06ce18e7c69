"""Recording the run as a GIF or MP4: one frame grabbed from the canvas per drawn frame, written by imageio.

imageio is optional (``pip install robpath[record]``; MP4 also needs ``imageio-ffmpeg``); without it ``open``
raises RecordingError with what to install.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PySide6.QtGui import QImage

from robpath.errors import RobpathError

RECORD_FPS = 25
FORMATS = (".gif", ".mp4")


class RecordingError(RobpathError):
    pass


def frame_array(widget) -> np.ndarray:
    """(H, W, 3) uint8 RGB of what ``widget`` shows now."""
    image = widget.grab().toImage().convertToFormat(QImage.Format.Format_RGB888)
    w, h, stride = image.width(), image.height(), image.bytesPerLine()
    data = np.frombuffer(image.constBits(), np.uint8, count=stride * h).reshape(h, stride)
    rgb = data[:, :3 * w].reshape(h, w, 3)
    return rgb[: h - h % 2, : w - w % 2].copy()      # even sizes: MP4 encoders want them


class Recorder:
    """``Recorder(path)``; ``add(widget)`` per frame, ``close()`` to finish the file."""

    def __init__(self, path):
        self.path = Path(path)
        self.frames = 0
        suffix = self.path.suffix.lower()
        if suffix not in FORMATS:
            raise RecordingError(f"expected a recording file ending in {' or '.join(FORMATS)}, got '{self.path.name}'")
        try:
            import imageio.v2 as imageio
        except ImportError:
            raise RecordingError("recording needs imageio, which is not installed; install it with "
                                 "'pip install imageio' (or 'pip install robpath[record]')") from None
        try:
            if suffix == ".gif":
                self._writer = imageio.get_writer(self.path, mode="I", duration=1000 / RECORD_FPS, loop=0)
            else:
                self._writer = imageio.get_writer(self.path, fps=RECORD_FPS, macro_block_size=2)
        except Exception as err:     # imageio reports a missing plugin (ffmpeg) in several ways
            hint = " (MP4 needs 'pip install imageio-ffmpeg'; GIF works without it)" if suffix == ".mp4" else ""
            raise RecordingError(f"cannot record to {self.path}: {err}{hint}") from None

    def add(self, widget):
        self._writer.append_data(frame_array(widget))
        self.frames += 1

    def close(self):
        self._writer.close()
