"""The follower's control law and its limits (no ROS)."""
import dataclasses
import math

import pytest

from rgbd_people_tracking.follower.control_law import (
    VelocityCommand, braking_speed_limit, desired_velocity, ramp_toward)
from rgbd_people_tracking.follower.geometry import Pose2D
from rgbd_people_tracking.follower.params import FollowerParams
from rgbd_people_tracking.follower.person_follower import PersonFollower
from rgbd_people_tracking.follower.stop_conditions import StopReason
from rgbd_people_tracking.follower.tracks import PersonInRobotFrame, TrackedPerson, TrackState

DT = 0.05


def person_at(x, y, vx=0.0, vy=0.0, track_id=1):
    return PersonInRobotFrame(track_id, TrackState.VISIBLE, x, y, vx, vy, 0.0)


def run_static(params, target, steps, robot_pose=Pose2D()):
    """Steps a follower of track 1 (fixed-frame TrackedPerson `target`, robot not moving) and returns the outputs."""
    follower = PersonFollower(dataclasses.replace(params, initial_target_id=1))
    outputs = []
    for i in range(steps):
        now = 100.0 + i * DT
        follower.on_tracks(now, now, "odom", [target])
        outputs.append(follower.step(now, robot_pose))
    return outputs


def test_no_motion_when_the_target_stands_at_the_follow_distance_straight_ahead():
    command = desired_velocity(person_at(1.0, 0.0), FollowerParams())
    assert command.linear == pytest.approx(0.0)
    assert command.angular == pytest.approx(0.0)


def test_distance_error_gives_proportional_forward_speed():
    params = FollowerParams(distance_gain=0.8)
    assert desired_velocity(person_at(1.5, 0.0), params).linear == pytest.approx(0.8 * 0.5)
    assert desired_velocity(person_at(2.0, 0.0), params).linear == pytest.approx(0.8 * 1.0)
    # Closer than the follow distance: the law asks to back off (a limit removes it unless allow_reverse).
    assert desired_velocity(person_at(0.8, 0.0), params).linear == pytest.approx(-0.8 * 0.2)


def test_bearing_error_turns_towards_the_person():
    params = FollowerParams(bearing_gain=2.0)
    left = desired_velocity(person_at(1.0, 0.3), params)
    right = desired_velocity(person_at(1.0, -0.3), params)
    assert left.angular > 0 and right.angular < 0
    assert left.angular == pytest.approx(-right.angular)
    # At the follow distance the turn is the bearing term alone (v = (d - d_set) cos b, sin b v / d).
    d = math.hypot(1.0, 0.3)
    b = math.atan2(0.3, 1.0)
    v = params.distance_gain * (d - 1.0) * math.cos(b)
    assert left.angular == pytest.approx(2.0 * b + v * math.sin(b) / d)


def test_person_beside_the_robot_makes_it_turn_without_driving():
    command = desired_velocity(person_at(0.0, 2.0), FollowerParams())
    assert command.linear == pytest.approx(0.0, abs=1e-12)
    assert command.angular > 0
    behind = desired_velocity(person_at(-2.0, 0.1), FollowerParams())
    assert behind.linear == 0.0


def test_walking_person_is_fed_forward():
    # Person at the follow distance walking straight away at 0.9 m/s: the robot should match 0.9 m/s.
    command = desired_velocity(person_at(1.0, 0.0, vx=0.9), FollowerParams())
    assert command.linear == pytest.approx(0.9)
    no_feedforward = desired_velocity(person_at(1.0, 0.0, vx=0.9), FollowerParams(velocity_feedforward=0.0))
    assert no_feedforward.linear == pytest.approx(0.0)
    # Person walking sideways (to the left) at 1.0 m/s at 2 m: turn rate 1/2 rad/s fed forward.
    sideways = desired_velocity(person_at(2.0, 0.0, vy=1.0), FollowerParams())
    assert sideways.angular == pytest.approx(0.5)


def test_forward_speed_never_exceeds_max_linear_speed():
    params = FollowerParams(max_linear_speed=0.7)
    outputs = run_static(params, TrackedPerson(1, TrackState.VISIBLE, 8.0, 0.0), 100)
    speeds = [o.command.linear for o in outputs]
    assert max(speeds) == pytest.approx(0.7)
    assert speeds[-1] == pytest.approx(0.7)


def test_speeding_up_is_limited_by_max_linear_accel():
    params = FollowerParams(max_linear_accel=0.5)
    outputs = run_static(params, TrackedPerson(1, TrackState.VISIBLE, 8.0, 0.0), 20)
    speeds = [o.command.linear for o in outputs]
    assert speeds[0] == 0.0  # first step: no time has passed
    steps = [b - a for a, b in zip(speeds, speeds[1:])]
    assert max(steps) == pytest.approx(0.5 * DT)
    assert speeds[-1] == pytest.approx(0.5 * DT * 19)


def test_turning_is_limited_by_max_angular_speed_and_accel():
    params = FollowerParams(max_angular_speed=0.8, max_angular_accel=2.0)
    outputs = run_static(params, TrackedPerson(1, TrackState.VISIBLE, 1.0, 1.5), 40)
    rates = [o.command.angular for o in outputs]
    assert max(rates) == pytest.approx(0.8)
    steps = [b - a for a, b in zip(rates, rates[1:])]
    assert max(steps) == pytest.approx(2.0 * DT)


def test_stopping_is_limited_by_max_linear_decel():
    params = FollowerParams(max_linear_decel=2.0, max_linear_speed=1.0, initial_target_id=1)
    follower = PersonFollower(params)
    now = 10.0
    for _ in range(80):  # reach full speed
        follower.on_tracks(now, now, "odom", [TrackedPerson(1, TrackState.VISIBLE, 8.0, 0.0)])
        output = follower.step(now, Pose2D())
        now += DT
    assert output.command.linear == pytest.approx(1.0)
    speeds = []
    for _ in range(15):  # the target is gone: the robot must stop, at 2 m/s^2
        follower.on_tracks(now, now, "odom", [])
        output = follower.step(now, Pose2D())
        assert output.reason == StopReason.TARGET_LOST
        speeds.append(output.command.linear)
        now += DT
    assert speeds[0] == pytest.approx(1.0 - 2.0 * DT)
    assert speeds[9] == pytest.approx(0.0, abs=1e-9)  # 1.0 m/s / 2.0 m/s^2 = 0.5 s = 10 steps
    assert speeds[-1] == 0.0


def test_never_drives_forward_closer_than_min_distance():
    params = FollowerParams(min_distance=0.5)
    # Even a target walking away fast (feed-forward asks for speed) is not approached inside 0.5 m.
    outputs = run_static(params, TrackedPerson(1, TrackState.VISIBLE, 0.45, 0.0, vx=1.0), 20)
    assert all(o.command.linear == 0.0 for o in outputs)
    assert all(o.reason == StopReason.TARGET_TOO_CLOSE for o in outputs)


def test_still_turns_towards_a_target_that_is_too_close():
    outputs = run_static(FollowerParams(), TrackedPerson(1, TrackState.VISIBLE, 0.3, 0.2), 20)
    assert outputs[-1].reason == StopReason.TARGET_TOO_CLOSE
    assert outputs[-1].command.linear == 0.0
    assert outputs[-1].command.angular > 0.3


def test_forward_speed_allows_stopping_before_min_distance():
    params = FollowerParams(min_distance=0.5, max_linear_decel=4.0)
    # Person at 0.6 m walking away at 2 m/s: feed-forward wants 2 m/s, braking allows sqrt(2*4*0.1).
    outputs = run_static(params, TrackedPerson(1, TrackState.VISIBLE, 0.6, 0.0, vx=2.0), 60)
    assert outputs[-1].command.linear == pytest.approx(math.sqrt(0.8))
    assert braking_speed_limit(0.1, 4.0) == pytest.approx(math.sqrt(0.8))
    assert braking_speed_limit(-0.1, 4.0) == 0.0


def test_backs_away_only_when_reverse_is_allowed():
    target = TrackedPerson(1, TrackState.VISIBLE, 0.6, 0.0)
    forward_only = run_static(FollowerParams(), target, 30)
    assert min(o.command.linear for o in forward_only) == 0.0
    reverse = run_static(FollowerParams(allow_reverse=True, max_reverse_speed=0.2, distance_gain=2.0), target, 30)
    assert reverse[-1].command.linear == pytest.approx(-0.2)


def test_target_position_is_taken_relative_to_the_robot_pose():
    # Robot at (2, 1) facing +y; a person at (2, 3) in odom is 2 m straight ahead.
    outputs = run_static(FollowerParams(), TrackedPerson(1, TrackState.VISIBLE, 2.0, 3.0), 5,
                         robot_pose=Pose2D(2.0, 1.0, math.pi / 2))
    assert outputs[-1].target.x == pytest.approx(2.0)
    assert outputs[-1].target.y == pytest.approx(0.0, abs=1e-12)
    assert outputs[-1].command.angular == pytest.approx(0.0, abs=1e-9)
    assert outputs[-1].command.linear > 0


def test_ramp_toward_brakes_before_reversing():
    # 0.5 m/s forward, asked for -0.5 m/s, decel 2, accel 1, dt 0.3: 0.25 s braking, 0.05 s at accel 1.
    assert ramp_toward(0.5, -0.5, 0.3, 1.0, 2.0) == pytest.approx(-0.05)
    assert ramp_toward(0.5, -0.5, 0.1, 1.0, 2.0) == pytest.approx(0.3)
    assert ramp_toward(0.2, 0.1, 1.0, 1.0, 2.0) == pytest.approx(0.1)  # reaches, no overshoot
    assert ramp_toward(-0.2, -0.6, 0.1, 1.0, 2.0) == pytest.approx(-0.3)  # speeding up backwards uses accel
    assert ramp_toward(0.3, 0.9, 0.0, 1.0, 2.0) == 0.3


def test_velocity_command_defaults_to_stop():
    assert VelocityCommand() == VelocityCommand(0.0, 0.0)
