"""Rendered people read as people to OpenCV's default HOG detector on their ground-truth windows,
and clutter (poles, coat racks, boxes, floor, walls) does not (synthetic-data.md: at threshold 0 about
92 % of unoccluded people pass and 0.2 % of non-people)."""
from dataclasses import replace

import numpy as np
import pytest

from rgbd_people_tracking_tooling.harness.hog_check import hog_score, munaro_window, person_window
from rgbd_people_tracking_tooling.harness.renderer import ScenarioRenderer
from rgbd_people_tracking_tooling.harness.scenario import load_scenario

FRAMES = [('ci_short', (0.0, 0.6, 1.2)), ('obstacles', (0.0, 5.0, 10.0, 15.0))]


def _inside(window, camera):
    left, top, width, height = window
    return left >= 0 and top >= 0 and left + width <= camera.width and top + height <= camera.height


def _clutter_windows(frame, scenario, rng):
    """Person-sized windows (1.75 m) standing on every obstacle and on random floor spots, away from people."""
    t_optical_odom = np.linalg.inv(frame.t_odom_optical)
    spots = [(o.x, o.y) for o in scenario.obstacles]
    spots += [(rng.uniform(2.0, 10.0), rng.uniform(-3.0, 3.0)) for _ in range(8)]
    windows = []
    for x, y in spots:
        points = np.array([[x, y, 1.75, 1.0], [x, y, 0.0, 1.0]]) @ t_optical_odom.T
        if (points[:, 2] < 0.5).any():
            continue
        pixels = frame.rgb_camera.project(points[:, :3])
        window = munaro_window(pixels[0], pixels[1])
        centre = window[0] + window[2] / 2
        near_person = any(abs(centre - (p.box[0] + p.box[2] / 2)) < 0.6 * window[2] and p.visibility > 0.05
                          for p in frame.people)
        if _inside(window, frame.rgb_camera) and not near_person:
            windows.append(window)
    return windows


@pytest.fixture(scope='module')
def scores():
    rng = np.random.default_rng(0)
    people, clutter = [], []
    for name, times in FRAMES:
        scenario = replace(load_scenario(name), depth_resolution='qqvga')
        renderer = ScenarioRenderer(scenario)
        for t in times:
            frame = renderer.render(t)
            for person in frame.people:
                window = person_window(frame, person)
                if person.visibility >= 0.9 and _inside(window, frame.rgb_camera):
                    people.append(hog_score(frame.rgb, window))
            clutter += [hog_score(frame.rgb, w) for w in _clutter_windows(frame, scenario, rng)]
    return np.array(people), np.array(clutter)


def test_unoccluded_people_score_as_people(scores):
    people, _ = scores
    assert len(people) >= 12
    assert (people > 0).mean() >= 0.8
    assert np.median(people) > 0.5


def test_clutter_does_not_score_as_people(scores):
    people, clutter = scores
    assert len(clutter) >= 20
    assert (clutter > 0).mean() <= 0.05
    assert np.median(clutter) < np.percentile(people, 10) - 1.0


def test_a_shifted_window_scores_lower():
    frame = ScenarioRenderer(replace(load_scenario('ci_short'), depth_resolution='qqvga')).render(0.6)
    person = max(frame.people, key=lambda p: p.visibility * p.box[3])
    left, top, width, height = person_window(frame, person)
    centred = hog_score(frame.rgb, (left, top, width, height))
    shifted = hog_score(frame.rgb, (left + 0.3 * width, top, width, height))
    assert shifted < centred - 1.0
