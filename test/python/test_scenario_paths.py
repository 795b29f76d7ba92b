"""Timed paths: speeds, waits, appearing and vanishing, curves through the waypoints, the gait."""
import math

import numpy as np
import pytest

from rgbd_people_tracking_tooling.harness.scenario import parse_scenario
from rgbd_people_tracking_tooling.harness.scene import Scene
from rgbd_people_tracking_tooling.harness.trajectory import GAIT_RAMP_SECONDS, TimedPath, Waypoint


def test_straight_leg_at_constant_speed_then_standing_at_the_end():
    path = TimedPath([Waypoint(0.0, 0.0, speed=1.0), Waypoint(4.0, 0.0)])
    middle = path.state(2.0)
    assert (middle.x, middle.y, middle.speed, middle.heading) == pytest.approx((2.0, 0.0, 1.0, 0.0))
    end = path.state(10.0)
    assert end.exists and (end.x, end.speed, end.gait_amplitude) == pytest.approx((4.0, 0.0, 0.0))
    assert path.velocity(2.0) == pytest.approx((1.0, 0.0))


def test_wait_at_a_waypoint_and_per_leg_speeds():
    path = TimedPath([Waypoint(0.0, 0.0, wait=2.0, speed=0.5), Waypoint(1.0, 0.0, speed=2.0), Waypoint(1.0, 4.0)])
    assert path.state(1.0).x == 0.0 and path.state(1.0).speed == 0.0
    assert path.state(3.0).x == pytest.approx(0.5)
    assert path.state(5.0).y == pytest.approx(2.0) and path.state(5.0).speed == pytest.approx(2.0)
    assert path.end_time == pytest.approx(2.0 + 2.0 + 2.0)


def test_appearing_late_and_vanishing_at_the_end():
    path = TimedPath([Waypoint(0.0, 0.0, speed=1.0), Waypoint(2.0, 0.0)], start_time=3.0, vanish=True)
    assert not path.state(2.9).exists
    assert path.state(4.0).exists and path.state(4.0).x == pytest.approx(1.0)
    assert not path.state(5.1).exists


def test_curve_passes_through_every_waypoint_and_turns_smoothly():
    points = [(0.0, 0.0), (3.0, 1.0), (5.0, -1.0), (8.0, 0.0)]
    path = TimedPath([Waypoint(x, y, speed=1.0) for x, y in points], curve=True)
    dense = {tuple(np.round(p, 6)) for p in path.polyline}
    assert all(tuple(np.round(p, 6)) in dense for p in points)
    headings = np.unwrap([path.state(t).heading for t in np.linspace(0.0, path.end_time, 200)])
    assert np.abs(np.diff(headings)).max() < 0.15
    assert path.length > math.dist(points[0], points[-1])


def test_gait_swings_up_when_walking_and_is_still_when_standing():
    path = TimedPath([Waypoint(0.0, 0.0, wait=1.0, speed=1.4), Waypoint(6.0, 0.0)])
    assert path.state(0.5).gait_amplitude == 0.0
    assert 0.0 < path.state(1.0 + GAIT_RAMP_SECONDS / 2).gait_amplitude < 1.0
    assert path.state(2.5).gait_amplitude == pytest.approx(1.0)
    slow = TimedPath([Waypoint(0.0, 0.0, speed=0.4), Waypoint(6.0, 0.0)])
    assert slow.state(5.0).gait_amplitude < 0.5


def test_one_point_path_stands_facing_the_given_way():
    scenario = parse_scenario({'people': [{'id': 4, 'path': [[2.0, 1.0]], 'facing': 90}]}, 'test')
    state = Scene(scenario).people[0].path.state(3.0)
    assert (state.x, state.y, state.speed) == (2.0, 1.0, 0.0)
    assert state.heading == pytest.approx(math.pi / 2)


def test_robot_pose_follows_its_path_and_faces_along_it():
    scenario = parse_scenario({'robot': {'path': [[0.0, 0.0], [0.0, 3.0]], 'speed': 0.5}, 'people': []}, 'test')
    scene = Scene(scenario)
    assert scene.robot_pose(2.0) == pytest.approx((0.0, 1.0, math.pi / 2))
    fixed = Scene(parse_scenario({'robot': {'pose': [1.0, 2.0, 90.0]}, 'people': []}, 'test'))
    assert fixed.robot_pose(5.0) == pytest.approx((1.0, 2.0, math.pi / 2))
