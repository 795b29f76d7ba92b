"""The closed-loop pass criteria computed from a run, and the idealised tracker behind the kinematic loop."""
import pytest

from rgbd_people_tracking_tooling.simulation.follow_metrics import FollowSample, evaluate_following
from rgbd_people_tracking.follower.geometry import Pose2D
from rgbd_people_tracking_tooling.simulation.scripted_people import GroundTruthTracker, WalkingPerson
from rgbd_people_tracking.follower.tracks import TrackState


def sample(t, robot_x, target, linear=0.5, followed_id=1, reason="following"):
    return FollowSample(t, Pose2D(robot_x, 0.0, 0.0), target, linear, 0.0, followed_id, reason)


def test_fractions_count_distance_band_and_field_of_view():
    samples = [sample(0.0, 0.0, (1.0, 0.0)),    # in band, in view
               sample(0.1, 0.0, (2.0, 0.0)),    # too far
               sample(0.2, 0.0, (1.0, 1.0)),    # 1.41 m but 45 deg off the heading
               sample(0.3, 0.0, (-1.0, 0.0))]   # behind
    report = evaluate_following(samples, band=(0.7, 1.5), half_fov_deg=28.5)
    assert report.fraction_in_band == pytest.approx(3 / 4)
    assert report.fraction_in_view == pytest.approx(2 / 4)
    assert report.fraction_in_band_and_view == pytest.approx(1 / 4)


def test_the_view_is_judged_from_the_camera_and_the_distance_from_the_robot_centre():
    # 1.0 m from the centre, 0.5 m to the side: 26.6 deg off the centre's heading, but 32 deg off the
    # axis of a camera 0.2 m ahead of the centre (out of a Kinect's 28.5 deg half view).
    samples = [sample(0.0, 0.0, (1.0, 0.5))]
    assert evaluate_following(samples, band=(0.8, 1.5)).fraction_in_view == 1.0
    on_the_front = evaluate_following(samples, band=(0.8, 1.5), camera_xy=(0.2, 0.0))
    assert on_the_front.fraction_in_view == 0.0
    assert on_the_front.fraction_in_band == 1.0


def test_swaps_show_as_several_followed_ids():
    samples = [sample(0.0, 0.0, (1.0, 0.0), followed_id=None), sample(0.1, 0.0, (1.0, 0.0), followed_id=3),
               sample(0.2, 0.0, (1.0, 0.0), followed_id=5)]
    assert evaluate_following(samples).followed_ids == (3, 5)


def test_stop_delay_is_when_the_robot_stands_still_for_good_after_the_target_left():
    samples = [sample(0.0, 0.0, (1.0, 0.0)), sample(1.0, 0.5, None, linear=0.4),
               sample(1.2, 0.6, None, linear=0.0), sample(1.3, 0.6, None, linear=0.2),  # moved again
               sample(1.4, 0.6, None, linear=0.0), sample(1.5, 0.6, None, linear=0.0)]
    assert evaluate_following(samples, leave_time=1.0).stop_delay == pytest.approx(0.4)
    still_moving = samples + [sample(1.6, 0.7, None, linear=0.3)]
    assert evaluate_following(still_moving, leave_time=1.0).stop_delay is None


def test_evaluation_without_the_target_is_an_error():
    with pytest.raises(ValueError, match="no sample with the target present"):
        evaluate_following([sample(0.0, 0.0, None)])


def test_idealised_tracker_occludes_predicts_and_deletes():
    target = WalkingPerson(1, [(4.0, 0.0), (4.0, 10.0)], speed=1.0, leave_time=2.0)
    blocker = WalkingPerson(2, [(1.5, 0.0)], speed=1.0)
    tracker = GroundTruthTracker([target, blocker], delete_after=1.0)
    robot = Pose2D(0.0, 0.0, 0.0)
    # Start: the blocker stands in the line of sight, the target has never been seen: no track yet.
    assert [t.track_id for t in tracker.tracks(0.0, robot)] == [2]
    by_id = {t.track_id: t for t in tracker.tracks(1.5, robot)}   # target at (4, 1.5): clear of the blocker
    assert by_id[1].state == TrackState.VISIBLE and by_id[1].vy == pytest.approx(1.0)
    assert tracker.tracks(1.9, robot)[0].state == TrackState.VISIBLE  # last detection, at (4, 1.9)
    by_id = {t.track_id: t for t in tracker.tracks(2.5, robot)}   # left at 2.0: predicted on
    assert by_id[1].state == TrackState.OCCLUDED
    assert by_id[1].y == pytest.approx(2.5) and by_id[1].time_since_detection == pytest.approx(0.6)
    assert 1 not in {t.track_id for t in tracker.tracks(3.0, robot)}  # deleted 1 s after the last detection
