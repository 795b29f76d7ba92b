"""Scores image windows with OpenCV's default HOG people detector, Munaro style (synthetic-data.md).

The window spans from the projected top of the head to the projected floor point, the person filling
0.75 of its height (the 96-in-128 convention), width = height / 2; the crop is padded by edge
replication where it leaves the image, resized to 64x128, and scored as descriptor . w + b with
`cv2.HOGDescriptor_getDefaultPeopleDetector()`. Used to check that rendered people read as people
and rendered clutter does not.
"""
import cv2
import numpy as np

PERSON_FILL = 0.75

_hog = None
_weights = None


def _detector():
    global _hog, _weights
    if _hog is None:
        _hog = cv2.HOGDescriptor()
        _weights = np.asarray(cv2.HOGDescriptor_getDefaultPeopleDetector(), dtype=np.float64).ravel()
    return _hog, _weights


def munaro_window(top_pixel, bottom_pixel):
    """(left, top, width, height) of the window for a person from head top to floor point (pixels)."""
    (u_top, v_top), (u_bottom, v_bottom) = top_pixel, bottom_pixel
    person = max(v_bottom - v_top, 1.0)
    height = person / PERSON_FILL
    width = height / 2.0
    centre_u = (u_top + u_bottom) / 2.0
    centre_v = (v_top + v_bottom) / 2.0
    return centre_u - width / 2.0, centre_v - height / 2.0, width, height


def hog_score(image, window):
    """HOG people-detector score of `window` (left, top, width, height) in a BGR image."""
    hog, weights = _detector()
    left, top, width, height = (int(round(v)) for v in window)
    width, height = max(width, 2), max(height, 4)
    rows, cols = image.shape[:2]
    pad = max(0, -left, -top, left + width - cols, top + height - rows)
    padded = cv2.copyMakeBorder(image, pad, pad, pad, pad, cv2.BORDER_REPLICATE) if pad else image
    crop = padded[top + pad:top + pad + height, left + pad:left + pad + width]
    patch = cv2.resize(crop, (64, 128), interpolation=cv2.INTER_AREA if height > 128 else cv2.INTER_LINEAR)
    descriptor = hog.compute(patch).ravel()
    return float(descriptor @ weights[:-1] + weights[-1])


def person_window(frame, person):
    """Munaro window of a rendered person from its ground truth (floor point and height)."""
    t_optical_odom = np.linalg.inv(frame.t_odom_optical)
    x, y, _ = person.floor_point
    points = np.array([[x, y, person.height, 1.0], [x, y, 0.0, 1.0]]) @ t_optical_odom.T
    pixels = frame.rgb_camera.project(points[:, :3])
    return munaro_window(pixels[0], pixels[1])
