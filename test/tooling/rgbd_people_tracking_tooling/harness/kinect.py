"""Kinect v1 depth sensor model (synthetic-data.md), applied to a clean VGA depth image.

- Projector shadows: the IR projector sits BASELINE metres to the right (+x of the optical frame);
  a surface point is dark when a nearer surface lies on the projector's ray to it. Along an image
  row the projector sees the point of pixel u at column u - d(u), d = fx * BASELINE / z the
  disparity, so pixel u is shadowed when some pixel to its right maps to a smaller projector column.
  Shadows thus fall on the left of objects, as in real Kinect images.
- Depth edges: pixels next to a disparity jump above EDGE_DISPARITY_JUMP are lost with probability
  EDGE_DROPOUT; any other pixel with probability RANDOM_DROPOUT.
- Noise and quantisation: disparity gets Gaussian noise and is rounded to 1/8 pixel. The Gaussian
  part is chosen so that noise plus rounding together have the measured standard deviation
  sigma_z = 1.425e-3 * z^2 (the rounding alone contributes step / sqrt(12) in disparity).
- Range: measured depths outside 0.5 .. 9 m, shadowed and dropped pixels are NaN.
The disparity is that of the VGA sensor whatever the output resolution: lower resolutions are the
VGA measurement subsampled (image[::k, ::k]), as the device does.
"""
import math

import numpy as np

BASELINE = 0.075            # metres, projector to camera
FOCAL_VGA = 525.0
DEPTH_NOISE_COEFF = 1.425e-3  # sigma_z = coeff * z^2, metres
DISPARITY_STEP = 1.0 / 8.0  # pixels
EDGE_DISPARITY_JUMP = 1.0   # pixels between 4-neighbours
EDGE_DROPOUT = 0.6
RANDOM_DROPOUT = 0.003
MIN_RANGE, MAX_RANGE = 0.5, 9.0

_FB = FOCAL_VGA * BASELINE
# total disparity sigma equivalent to sigma_z = coeff z^2 is coeff * f * b; remove the rounding share
_TOTAL_DISPARITY_SIGMA = DEPTH_NOISE_COEFF * _FB
GAUSSIAN_DISPARITY_SIGMA = math.sqrt(max(_TOTAL_DISPARITY_SIGMA ** 2 - DISPARITY_STEP ** 2 / 12.0, 0.0))


def projector_shadow(disparity):
    """Boolean mask of pixels the projector cannot light; `disparity` is 0 where there is nothing."""
    height, width = disparity.shape
    columns = np.arange(width, dtype=np.float32)[None, :]
    projector_column = np.where(disparity > 0, columns - disparity, np.float32(np.inf))
    # smallest projector column among the pixels strictly to the right of each pixel
    right_min = np.minimum.accumulate(projector_column[:, ::-1], axis=1)[:, ::-1]
    right_min = np.concatenate([right_min[:, 1:], np.full((height, 1), np.inf, np.float32)], axis=1)
    return (disparity > 0) & (right_min < projector_column - np.float32(0.25))


def depth_edges(disparity):
    """Pixels on either side of a disparity jump between 4-neighbours."""
    jump = np.float32(EDGE_DISPARITY_JUMP)
    edges = np.zeros(disparity.shape, dtype=bool)
    horizontal = np.abs(np.diff(disparity, axis=1)) > jump
    vertical = np.abs(np.diff(disparity, axis=0)) > jump
    edges[:, 1:] |= horizontal
    edges[:, :-1] |= horizontal
    edges[1:, :] |= vertical
    edges[:-1, :] |= vertical
    return edges


def kinect_depth(clean_depth, rng):
    """Noisy Kinect depth (float32 metres, NaN missing) from a clean VGA depth image (inf = nothing)."""
    clean = np.asarray(clean_depth, dtype=np.float32)
    surface = np.isfinite(clean) & (clean > 0)
    fb = np.float32(_FB)
    with np.errstate(divide='ignore'):
        disparity = np.where(surface, fb / clean, np.float32(0.0))
    lost = projector_shadow(disparity)
    draws = rng.random(clean.shape, dtype=np.float32)
    lost |= draws < np.float32(RANDOM_DROPOUT)
    lost |= depth_edges(disparity) & (draws > np.float32(1.0 - EDGE_DROPOUT))
    noisy = disparity + rng.standard_normal(clean.shape, dtype=np.float32) * np.float32(GAUSSIAN_DISPARITY_SIGMA)
    steps = np.float32(1.0 / DISPARITY_STEP)
    quantised = np.round(noisy * steps) / steps
    with np.errstate(divide='ignore', invalid='ignore'):
        measured = fb / quantised
    valid = surface & ~lost & (quantised > 0) & (measured >= MIN_RANGE) & (measured <= MAX_RANGE)
    return np.where(valid, measured, np.float32(np.nan)).astype(np.float32)
