"""rviz under a virtual X server, and what its screenshots show.

colour_for_id mirrors rgbd_people_tracking::colorForId (src/ros/track_visualization.cpp): golden-ratio
hue steps, full saturation and value; the tracker draws each track's markers, trail, label and image
box in it. colour_pixels counts the screenshot pixels close to such a colour.
"""
import math
import time
from pathlib import Path

import numpy as np

GOLDEN_RATIO_CONJUGATE = 0.618033988749895


def colour_for_id(track_id):
    """(r, g, b) in 0..255 of a track id, as colorForId computes it."""
    hue = math.fmod(track_id * GOLDEN_RATIO_CONJUGATE, 1.0) * 6.0
    x = 1.0 - abs(math.fmod(hue, 2.0) - 1.0)
    sector = int(hue)
    r, g, b = {0: (1, x, 0), 1: (x, 1, 0), 2: (0, 1, x), 3: (0, x, 1), 4: (x, 0, 1)}.get(sector, (1, 0, x))
    return tuple(int(255 * c) for c in (r, g, b))


def colour_pixels(rgb_image, colour, tolerance=20):
    """Pixels of an HxWx3 RGB image within `tolerance` of `colour` in every channel."""
    difference = np.abs(rgb_image.astype(np.int16) - np.array(colour, dtype=np.int16))
    return int(np.count_nonzero(difference.max(axis=2) <= tolerance))


def read_rgb(path):
    import cv2
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if image is None:
        raise ValueError(f'{path}: not a readable image')
    return image[:, :, ::-1]


class VirtualDisplay:
    """Xvfb on a display number it picks itself (-displayfd), started in a ProcessGroup."""

    def __init__(self, processes, size='1280x1024x24', timeout=20.0):
        self.process = processes.start('xvfb', ['Xvfb', '-displayfd', '1', '-screen', '0', size, '+extension', 'GLX',
                                                '-nolisten', 'tcp', '-noreset'])
        deadline = time.monotonic() + timeout
        while True:
            number = self._announced_number()
            if number is not None:
                self.display = f':{number}'
                return
            if not self.process.running():
                raise RuntimeError(f'Xvfb exited: {self.process.log_tail()}')
            if time.monotonic() > deadline:
                raise TimeoutError(f'Xvfb announced no display in {timeout:.0f} s')
            time.sleep(0.1)

    def _announced_number(self):
        for line in Path(self.process.log_path).read_text(errors='replace').splitlines():
            if line.strip().isdigit():
                return int(line.strip())
        return None

    def screenshot(self, processes, path, name='screenshot'):
        """`import -window root` of the whole screen into path (PNG)."""
        code = processes.run(name, ['/usr/bin/import', '-display', self.display, '-window', 'root', str(path)],
                             timeout=30.0)
        if code != 0 or not Path(path).is_file():
            raise RuntimeError(f'import -window root failed ({code}); see {processes.log_dir / (name + ".log")}')
        return Path(path)
