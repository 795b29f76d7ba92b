"""Finite but absurd numbers from the tracker or tf (x = 1.8e308, a velocity of 1.7e308) are refused
before the control law, which would overflow on them and turn at full rate while "following"."""
import math
from types import SimpleNamespace

import pytest

from rgbd_people_tracking.follower.geometry import Pose2D, pose_from_transform
from rgbd_people_tracking.follower.params import FollowerParams
from rgbd_people_tracking.follower.person_follower import PersonFollower
from rgbd_people_tracking.follower.tracks import people_from_track_array


def fake_track(track_id, x, y, vx=0.0, vy=0.0, covariance=None, time_since_detection=0.0):
    return SimpleNamespace(id=track_id, state=1, position=SimpleNamespace(x=x, y=y, z=0.0),
                           velocity=SimpleNamespace(x=vx, y=vy, z=0.0), time_since_detection=time_since_detection,
                           covariance=covariance if covariance is not None else [0.01] * 16)


def track_array(*tracks):
    return SimpleNamespace(header=SimpleNamespace(frame_id="odom"), tracks=list(tracks))


@pytest.mark.parametrize("track, field", [
    (fake_track(1, 1.79e308, 0.0), "x"),  # 1.8e308 itself parses as inf
    (fake_track(1, 2.0, -1e7), "y"),
    (fake_track(1, 2.0, 0.0, vx=1.7e308), "vx"),
    (fake_track(1, 2.0, 0.0, vy=-300.0), "vy"),
    (fake_track(1, 2.0, 0.0, time_since_detection=1e300), "time_since_detection"),
    (fake_track(1, 2.0, 0.0, time_since_detection=-1.0), "time_since_detection"),
    (fake_track(1, 2.0, 0.0, covariance=[1e308] * 16), "covariance[0]"),
    (fake_track(1, 2.0, 0.0, covariance=[0.01] * 15 + [math.inf]), "covariance[15]"),
])
def test_an_absurd_track_is_ignored_with_its_field_named(track, field):
    people, problems = people_from_track_array(track_array(track, fake_track(2, 2.0, 0.5)))
    assert [p.track_id for p in people] == [2]
    assert len(problems) == 1 and "track 1: " in problems[0] and field in problems[0], problems


def follow(message, robot_pose=Pose2D()):
    follower = PersonFollower(FollowerParams(initial_target_id=1))
    output = None
    for k in range(10):
        now = 100.0 + 0.05 * k
        people, _ = people_from_track_array(message)
        follower.on_tracks(now, now, "odom", people)
        output = follower.step(now, robot_pose)
    return output


@pytest.mark.parametrize("bad", [fake_track(1, 1.79e308, 0.0), fake_track(1, 2.0, 0.0, vx=1.7e308),
                                 fake_track(1, 2.0, 0.0, vy=1.7e308)])
def test_an_absurd_target_stops_the_robot_instead_of_turning_at_full_rate(bad):
    output = follow(track_array(bad))
    assert output.stopped, output.status_text()
    assert output.command.linear == 0.0 and output.command.angular == 0.0


def test_a_sane_target_is_still_followed():
    output = follow(track_array(fake_track(1, 3.0, 0.5, vx=0.3)))
    assert not output.stopped, output.status_text()
    assert math.isfinite(output.command.angular) and output.command.angular > 0.0  # person to the left


@pytest.mark.parametrize("transform, problem", [
    ((math.nan, 0.0, 0.0, 0.0, 0.0, 1.0), "translation.x is not finite"),
    ((0.0, 1.7e308, 0.0, 0.0, 0.0, 1.0), "translation.y = 1.7e+308 is absurd"),
    ((0.0, 0.0, 0.0, 0.0, 0.0, 0.0), "norm 0"),
    ((0.0, 0.0, 0.0, 0.0, 1e308, 1e308), "norm"),
    ((0.0, 0.0, 0.0, 0.0, math.inf, 1.0), "rotation.z is not finite"),
])
def test_an_absurd_robot_pose_from_tf_is_refused(transform, problem):
    pose, message = pose_from_transform(*transform)
    assert pose is None and problem in message, message


def test_a_robot_pose_from_tf_is_read_with_its_heading():
    pose, message = pose_from_transform(1.0, -2.0, 0.0, 0.0, math.sin(0.25), math.cos(0.25))
    assert message is None
    assert (pose.x, pose.y) == (1.0, -2.0) and pose.yaw == pytest.approx(0.5)
