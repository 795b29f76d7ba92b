"""Every reason the follower stops, each reported with its StopReason (no ROS)."""
import json
import math

import pytest

from rgbd_people_tracking.follower.geometry import Pose2D
from rgbd_people_tracking.follower.params import FollowerParams
from rgbd_people_tracking.follower.person_follower import PersonFollower
from rgbd_people_tracking.follower.stop_conditions import StopReason
from rgbd_people_tracking.follower.tracks import TrackedPerson, TrackState

VISIBLE, OCCLUDED = TrackState.VISIBLE, TrackState.OCCLUDED
DT = 0.05


def target(x=2.0, y=0.0, state=VISIBLE, time_since_detection=0.0, track_id=1):
    return TrackedPerson(track_id, state, x, y, time_since_detection=time_since_detection)


def moving_follower(**params):
    """A follower of track 1 that has been driving at full speed toward a far target for 3 s."""
    follower = PersonFollower(FollowerParams(initial_target_id=1, **params))
    now = 0.0
    for _ in range(60):
        follower.on_tracks(now, now, "odom", [target(x=6.0)])
        output = follower.step(now, Pose2D())
        now += DT
    assert output.reason == StopReason.FOLLOWING and output.command.linear > 1.0
    return follower, now


def test_stops_when_no_track_message_has_arrived():
    output = PersonFollower(FollowerParams(initial_target_id=1)).step(5.0, Pose2D())
    assert output.reason == StopReason.TRACKS_STALE
    assert "no track message" in output.detail


def test_stops_when_track_messages_are_stale_and_resumes_when_they_come_back():
    follower, now = moving_follower(stale_timeout=0.5)
    last_message = now - DT
    reasons = []
    while now < last_message + 1.0:
        output = follower.step(now, Pose2D())
        reasons.append((round(now - last_message, 3), output.reason))
        now += DT
    stale_from = min(age for age, reason in reasons if reason == StopReason.TRACKS_STALE)
    assert all(reason == StopReason.FOLLOWING for age, reason in reasons if age <= 0.5)
    assert 0.5 < stale_from <= 0.5 + DT + 1e-9
    assert output.command.linear == 0.0
    follower.on_tracks(now, now, "odom", [target(x=6.0)])
    assert follower.step(now, Pose2D()).reason == StopReason.FOLLOWING


def test_stale_also_means_old_stamps_arriving_late():
    follower = PersonFollower(FollowerParams(initial_target_id=1, stale_timeout=0.5))
    follower.on_tracks(9.3, 10.0, "odom", [target()])  # 0.7 s of pipeline latency
    output = follower.step(10.0, Pose2D())
    assert output.reason == StopReason.TRACKS_STALE
    assert "0.70 s old" in output.detail


def test_stops_when_the_target_is_occluded_longer_than_the_timeout():
    follower = PersonFollower(FollowerParams(initial_target_id=1, occlusion_timeout=2.0))
    now = 0.0
    follower.on_tracks(now, now, "odom", [target(), target(x=1.0, track_id=2)])
    follower.step(now, Pose2D())
    # Track 2 stands between the robot and the target: the occlusion is explained, so the robot keeps
    # following the prediction until the timeout.
    first_stop = None
    while now < 3.0:
        now += DT
        follower.on_tracks(now, now, "odom", [target(state=OCCLUDED, time_since_detection=now),
                                              target(x=1.0, track_id=2)])
        output = follower.step(now, Pose2D())
        if output.reason != StopReason.FOLLOWING and first_stop is None:
            first_stop = now
            assert output.reason == StopReason.TARGET_OCCLUDED_TOO_LONG
            assert "not detected for" in output.detail
    # Within one control period after the timeout.
    assert 2.0 - 1e-9 <= first_stop <= 2.0 + DT + 1e-9
    # Seen again, same id: following again.
    follower.on_tracks(now, now, "odom", [target(), target(x=1.0, track_id=2)])
    assert follower.step(now + DT, Pose2D()).reason == StopReason.FOLLOWING


def test_occlusion_timeout_holds_when_the_tracker_reports_no_time_since_detection():
    follower = PersonFollower(FollowerParams(initial_target_id=1, occlusion_timeout=1.0))
    now = 0.0
    reasons = {}
    while now < 1.5:
        follower.on_tracks(now, now, "odom", [target(state=OCCLUDED, time_since_detection=0.0),
                                              target(x=1.0, track_id=2)])
        reasons[round(now, 2)] = follower.step(now, Pose2D()).reason
        now += DT
    assert reasons[0.95] == StopReason.FOLLOWING
    assert reasons[1.05] == StopReason.TARGET_OCCLUDED_TOO_LONG


def test_stops_quickly_when_nothing_explains_the_missing_detections():
    follower = PersonFollower(FollowerParams(initial_target_id=1, vanish_timeout=0.25, occlusion_timeout=2.0))
    now = 0.0
    follower.on_tracks(now, now, "odom", [target()])
    follower.step(now, Pose2D())
    reasons = {}
    while now < 0.6:
        now += DT
        follower.on_tracks(now, now, "odom", [target(state=OCCLUDED, time_since_detection=now)])
        reasons[round(now, 2)] = follower.step(now, Pose2D())
    assert reasons[0.25].reason == StopReason.FOLLOWING
    assert reasons[0.3].reason == StopReason.TARGET_VANISHED
    assert "nobody in front of it" in reasons[0.3].detail


def test_target_predicted_outside_the_view_is_not_declared_vanished():
    follower = PersonFollower(FollowerParams(initial_target_id=1, camera_half_fov_deg=28.5))
    # 45 deg to the left: outside a Kinect's view, the robot turns toward the prediction.
    now = 0.0
    while now < 1.0:
        follower.on_tracks(now, now, "odom", [target(x=1.5, y=1.5, state=OCCLUDED, time_since_detection=now)])
        output = follower.step(now, Pose2D())
        now += DT
    assert output.reason == StopReason.FOLLOWING
    assert output.command.angular > 0


def test_person_beside_the_line_of_sight_does_not_explain_an_occlusion():
    follower = PersonFollower(FollowerParams(initial_target_id=1, occluder_clearance=0.4))
    now = 0.0
    while now < 0.6:
        follower.on_tracks(now, now, "odom", [target(state=OCCLUDED, time_since_detection=now),
                                              target(x=1.0, y=0.8, track_id=2)])
        output = follower.step(now, Pose2D())
        now += DT
    assert output.reason == StopReason.TARGET_VANISHED


def test_clock_going_back_stops_at_once_and_waits_for_fresh_tracks():
    follower, now = moving_follower()
    output = follower.step(now - 5.0, Pose2D())
    assert output.reason == StopReason.CLOCK_JUMP
    assert "back by" in output.detail
    assert output.command == output.command.__class__(0.0, 0.0)  # no deceleration ramp: time is meaningless
    assert follower.step(now - 5.0 + DT, Pose2D()).reason == StopReason.CLOCK_JUMP
    t = now - 5.0 + 2 * DT
    follower.on_tracks(t, t, "odom", [target(x=6.0)])
    output = follower.step(t, Pose2D())
    assert output.reason == StopReason.FOLLOWING
    # It starts again from rest, within the acceleration limit.
    assert output.command.linear == pytest.approx(FollowerParams().max_linear_accel * DT)


def test_clock_jumping_forward_by_a_lot_stops():
    follower, now = moving_follower(clock_jump_threshold=1.0)
    output = follower.step(now + 3.0, Pose2D())  # the last step was at now - DT
    assert output.reason == StopReason.CLOCK_JUMP
    assert "forward by 3.05 s" in output.detail
    assert output.command.linear == 0.0


def test_clock_step_below_the_jump_threshold_is_not_a_jump():
    follower, now = moving_follower(clock_jump_threshold=1.0, stale_timeout=0.5)
    follower.on_tracks(now + 0.8, now + 0.8, "odom", [target(x=6.0)])
    assert follower.step(now + 0.8, Pose2D()).reason == StopReason.FOLLOWING


def test_clock_jump_drops_a_nearest_in_front_lock_but_keeps_a_requested_id():
    nearest = PersonFollower(FollowerParams(initial_target_id=-1))
    nearest.on_tracks(1.0, 1.0, "odom", [target(track_id=4)])
    assert nearest.step(1.0, Pose2D()).target_id == 4
    nearest.step(0.0, Pose2D())
    assert nearest.selector.target_id is None
    requested = PersonFollower(FollowerParams(initial_target_id=4))
    requested.on_tracks(1.0, 1.0, "odom", [target(track_id=4)])
    requested.step(1.0, Pose2D())
    requested.step(0.0, Pose2D())
    assert requested.selector.target_id == 4


def test_track_stamps_going_back_mean_a_tracker_reset():
    follower, now = moving_follower(clock_jump_threshold=1.0)
    assert follower.on_tracks(now - 0.2, now, "odom", [target(x=6.0)]) is not None  # slightly old: ignored
    assert follower.step(now, Pose2D()).reason == StopReason.FOLLOWING
    assert follower.on_tracks(now - 30.0, now, "odom", [target(x=6.0)]) is None
    output = follower.step(now + DT, Pose2D())
    assert output.reason == StopReason.CLOCK_JUMP and "track time went back" in output.detail
    follower.on_tracks(now - 30.0 + DT, now + DT, "odom", [target(x=6.0)])
    assert follower.step(now + 2 * DT, Pose2D()).reason == StopReason.TRACKS_STALE  # stamps from 30 s ago


def test_track_message_from_the_future_is_ignored():
    follower = PersonFollower(FollowerParams(initial_target_id=1))
    ignored = follower.on_tracks(20.0, 10.0, "odom", [target()])
    assert "future" in ignored
    assert follower.step(10.0, Pose2D()).reason == StopReason.TRACKS_STALE


def test_other_person_in_the_path_stops_forward_motion():
    follower = PersonFollower(FollowerParams(initial_target_id=1, min_distance=0.5, path_half_width=0.45))
    now = 0.0
    while now < 1.0:
        follower.on_tracks(now, now, "odom", [target(x=3.0), target(x=0.4, y=0.2, track_id=2)])
        output = follower.step(now, Pose2D())
        now += DT
    assert output.reason == StopReason.PERSON_IN_PATH
    assert "track 2" in output.detail
    assert output.command.linear == 0.0


def test_other_person_beside_the_path_does_not_stop_the_robot():
    follower = PersonFollower(FollowerParams(initial_target_id=1, path_half_width=0.45))
    now = 0.0
    while now < 1.0:
        follower.on_tracks(now, now, "odom", [target(x=3.0), target(x=0.4, y=0.7, track_id=2)])
        output = follower.step(now, Pose2D())
        now += DT
    assert output.reason == StopReason.FOLLOWING and output.command.linear > 0.5


def test_stop_for_people_in_path_can_be_turned_off():
    follower = PersonFollower(FollowerParams(initial_target_id=1, stop_for_people_in_path=False))
    follower.on_tracks(0.0, 0.0, "odom", [target(x=3.0), target(x=0.4, track_id=2)])
    assert follower.step(0.0, Pose2D()).reason == StopReason.FOLLOWING


def test_stops_without_a_robot_pose_or_with_an_old_one():
    follower = PersonFollower(FollowerParams(initial_target_id=1, robot_pose_timeout=0.5))
    follower.on_tracks(1.0, 1.0, "odom", [target()])
    output = follower.step(1.0, None)
    assert output.reason == StopReason.ROBOT_POSE_UNAVAILABLE and "odom to base_link" in output.detail
    output = follower.step(1.05, Pose2D(), robot_pose_stamp=0.4)
    assert output.reason == StopReason.ROBOT_POSE_UNAVAILABLE and "0.65 s old" in output.detail
    assert follower.step(1.1, Pose2D(), robot_pose_stamp=1.08).reason == StopReason.FOLLOWING


def test_idle_request_stops():
    follower = PersonFollower(FollowerParams(initial_target_id=-5))
    follower.on_tracks(1.0, 1.0, "odom", [target()])
    output = follower.step(1.0, Pose2D())
    assert output.reason == StopReason.IDLE and output.stopped


def test_status_text_carries_state_reason_and_target():
    follower = PersonFollower(FollowerParams(initial_target_id=1))
    follower.on_tracks(1.0, 1.0, "odom", [target(x=1.5, y=1.5)])
    status = json.loads(follower.step(1.0, Pose2D()).status_text())
    assert status["state"] == "following" and status["reason"] == "following"
    assert status["target_id"] == 1 and status["mode"] == "id"
    assert status["distance"] == pytest.approx(math.hypot(1.5, 1.5), abs=1e-3)
    assert status["bearing_deg"] == pytest.approx(45.0)
    assert status["time"] == 1.0
    status = json.loads(follower.step(2.0, Pose2D()).status_text())
    assert status["state"] == "stopped" and status["reason"] == "tracks_stale"
    assert status["linear"] == 0.0 and status["time"] == 2.0


def test_changed_flag_marks_a_new_reason_only():
    follower = PersonFollower(FollowerParams(initial_target_id=1))
    assert follower.step(1.0, Pose2D()).changed
    assert not follower.step(1.05, Pose2D()).changed
    follower.on_tracks(1.1, 1.1, "odom", [target()])
    assert follower.step(1.1, Pose2D()).changed


def test_robot_slows_down_while_unexplained_misses_last():
    params = FollowerParams(initial_target_id=1, vanish_timeout=0.25)
    follower, now = moving_follower(vanish_timeout=0.25)
    speed_before = follower.step(now, Pose2D()).command.linear
    last_detection = now
    speeds = []
    for i in range(1, 10):
        t = now + i * DT
        follower.on_tracks(t, t, "odom", [target(x=6.0, state=OCCLUDED, time_since_detection=t - last_detection)])
        output = follower.step(t, Pose2D())
        speeds.append(output.command.linear)
        if i * DT <= 0.25:
            assert output.reason == StopReason.FOLLOWING and "slowing" in output.detail
        else:
            assert output.reason == StopReason.TARGET_VANISHED
    # Braking starts with the first miss, at the deceleration limit, instead of when the timeout expires:
    # the robot stands after speed / max_linear_decel, not vanish_timeout + speed / max_linear_decel.
    assert all(b < a for a, b in zip([speed_before] + speeds, speeds) if a > 0)
    assert speeds[0] == pytest.approx(speed_before - params.max_linear_decel * DT)
    standing_after = DT * (1 + next(i for i, v in enumerate(speeds) if v == 0.0))
    assert standing_after <= speed_before / params.max_linear_decel + DT
