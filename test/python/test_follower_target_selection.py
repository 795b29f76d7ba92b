"""Which person the follower follows: given id, nearest in front with lock-on, changes at run time."""
import math

from rgbd_people_tracking.follower.geometry import Pose2D
from rgbd_people_tracking.follower.params import FollowerParams
from rgbd_people_tracking.follower.person_follower import PersonFollower
from rgbd_people_tracking.follower.stop_conditions import StopReason
from rgbd_people_tracking.follower.target_selection import NEAREST_IN_FRONT, TargetSelector
from rgbd_people_tracking.follower.tracks import PersonInRobotFrame, TrackedPerson, TrackState

VISIBLE, OCCLUDED, NEW = TrackState.VISIBLE, TrackState.OCCLUDED, TrackState.NEW


class Scene:
    """A follower fed one TrackArray per step at 20 Hz, robot standing at the odom origin."""

    def __init__(self, **params):
        self.follower = PersonFollower(FollowerParams(**params))
        self.now = 50.0

    def step(self, *people, robot_pose=Pose2D()):
        self.follower.on_tracks(self.now, self.now, "odom", list(people))
        output = self.follower.step(self.now, robot_pose)
        self.now += 0.05
        return output


def person(track_id, x, y, state=VISIBLE, time_since_detection=0.0):
    return TrackedPerson(track_id, state, x, y, time_since_detection=time_since_detection)


def test_follows_the_given_id_even_when_someone_else_is_nearer():
    scene = Scene(initial_target_id=7)
    output = scene.step(person(3, 1.2, 0.0), person(7, 2.5, 0.5))
    assert output.reason == StopReason.FOLLOWING
    assert output.target_id == 7 and output.target.track_id == 7
    assert output.mode == "id"


def test_nearest_in_front_picks_the_nearest_visible_person_inside_the_acquisition_cone():
    scene = Scene(initial_target_id=NEAREST_IN_FRONT, acquire_half_angle_deg=30.0, acquire_max_distance=3.0)
    output = scene.step(
        person(1, -1.0, 0.0),                       # behind
        person(2, 1.0, 1.0),                        # 45 deg to the side
        person(3, 3.5, 0.0),                        # too far
        person(4, 1.1, 0.0, state=NEW),             # not confirmed
        person(5, 1.2, 0.1, state=OCCLUDED, time_since_detection=0.1),  # not currently seen
        person(6, 2.0, -0.5),                       # the one
        person(8, 2.5, 0.0))
    assert output.target_id == 6
    assert output.reason == StopReason.FOLLOWING


def test_nearest_in_front_waits_when_nobody_is_in_front():
    scene = Scene(initial_target_id=NEAREST_IN_FRONT)
    output = scene.step(person(1, -2.0, 0.0), person(2, 0.5, 2.0))
    assert output.reason == StopReason.NO_TARGET
    assert output.target_id is None
    assert output.command.linear == 0.0 and output.command.angular == 0.0


def test_nearest_in_front_is_judged_from_the_robot_pose():
    # Robot at (0, 0) facing +y: the person at (0, 2) is in front, the one at (1.5, 0) beside it.
    scene = Scene(initial_target_id=NEAREST_IN_FRONT)
    output = scene.step(person(1, 1.5, 0.0), person(2, 0.0, 2.0), robot_pose=Pose2D(0.0, 0.0, math.pi / 2))
    assert output.target_id == 2


def test_locks_on_to_the_chosen_person_when_someone_comes_nearer():
    scene = Scene(initial_target_id=NEAREST_IN_FRONT)
    assert scene.step(person(4, 2.0, 0.0)).target_id == 4
    output = scene.step(person(4, 2.0, 0.0), person(9, 0.9, 0.0))
    assert output.target_id == 4
    # Also through an occlusion by the nearer person.
    output = scene.step(person(4, 2.0, 0.0, state=OCCLUDED, time_since_detection=0.1), person(9, 0.9, 0.0))
    assert output.target_id == 4
    assert output.reason == StopReason.FOLLOWING


def test_does_not_swap_to_another_person_when_the_locked_target_is_deleted():
    scene = Scene(initial_target_id=NEAREST_IN_FRONT)
    assert scene.step(person(4, 1.5, 0.0), person(5, 2.5, 0.0)).target_id == 4
    for _ in range(10):
        output = scene.step(person(5, 2.5, 0.0))
        assert output.reason == StopReason.TARGET_LOST
        assert output.target_id == 4
        assert output.command.linear == 0.0


def test_target_can_be_changed_at_run_time():
    scene = Scene(initial_target_id=1)
    people = (person(1, 1.5, 0.3), person(2, 2.0, -0.4), person(3, 1.2, 0.0))
    assert scene.step(*people).target_id == 1
    scene.follower.request_target(2)
    assert scene.step(*people).target_id == 2
    scene.follower.request_target(NEAREST_IN_FRONT)
    output = scene.step(*people)
    assert output.target_id == 3 and output.mode == "nearest"
    scene.follower.request_target(-2)
    output = scene.step(*people)
    assert output.reason == StopReason.IDLE and output.mode == "idle" and output.target_id is None
    scene.follower.request_target(1)
    assert scene.step(*people).reason == StopReason.FOLLOWING


def test_requested_id_that_is_not_present_stops_and_says_so():
    scene = Scene(initial_target_id=12)
    output = scene.step(person(1, 1.5, 0.0))
    assert output.reason == StopReason.TARGET_NOT_SEEN
    assert "12" in output.detail
    assert output.command.linear == 0.0
    # It appears later: followed.
    assert scene.step(person(1, 1.5, 0.0), person(12, 2.0, 0.0)).reason == StopReason.FOLLOWING
    # And disappears: lost (deleted by the tracker), not "not seen".
    assert scene.step(person(1, 1.5, 0.0)).reason == StopReason.TARGET_LOST


def test_new_target_track_is_not_followed_until_confirmed():
    scene = Scene(initial_target_id=5)
    assert scene.step(person(5, 2.0, 0.0, state=NEW)).reason == StopReason.TARGET_NOT_CONFIRMED
    assert scene.step(person(5, 2.0, 0.0)).reason == StopReason.FOLLOWING


def test_equal_distances_choose_the_lower_id():
    selector = TargetSelector(FollowerParams())
    people = [PersonInRobotFrame(i, VISIBLE, 1.5, 0.0, 0.0, 0.0, 0.0) for i in (8, 3, 5)]
    assert selector.update(people).track_id == 3
    assert selector.locked_on
