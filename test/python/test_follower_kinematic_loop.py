"""The closed-loop criteria of issue 6 with the vision pipeline replaced by an idealised tracker (no ROS).

Robot: the simulated differential-drive base. People: scripted walkers. Tracks: what a perfect tracker
would publish (VISIBLE when in view and not hidden, else OCCLUDED at constant velocity), at 30 Hz,
50 ms late, optionally noisy. Pass: target kept 0.7 to 1.5 m away and in view >= 90 % of the time,
no swap, robot standing still within 0.5 s of the target leaving for good.
"""
import math
import os
import pathlib

import pytest

from rgbd_people_tracking_tooling.simulation.follow_metrics import evaluate_following, plot_top_view
from rgbd_people_tracking_tooling.simulation.kinematic_loop import run_kinematic_loop
from rgbd_people_tracking.follower.params import FollowerParams
from rgbd_people_tracking_tooling.simulation.scripted_people import (
    GroundTruthTracker, WalkingPerson, corridor_scene, hidden_behind)


def save_artefact(run, name):
    artefacts = os.environ.get("RGBD_PT_ARTIFACTS")
    if not artefacts:
        return
    pytest.importorskip("matplotlib")
    path = pathlib.Path(artefacts) / name
    path.parent.mkdir(parents=True, exist_ok=True)
    plot_top_view(path, run.samples, run.people_paths, "person follower, idealised tracker", target_id=1)


@pytest.mark.parametrize("position_noise, velocity_noise, seed", [(0.0, 0.0, 0), (0.05, 0.2, 1), (0.05, 0.2, 2)])
def test_follows_the_target_through_the_corridor_and_stops_when_it_leaves(position_noise, velocity_noise, seed):
    scene = corridor_scene()
    run = run_kinematic_loop(scene.people, target_id=scene.target_id, duration=scene.duration,
                             follower_params=FollowerParams(), position_noise=position_noise,
                             velocity_noise=velocity_noise, seed=seed)
    report = evaluate_following(run.samples, band=(0.7, 1.5), half_fov_deg=28.5, leave_time=scene.target_leaves)
    print(report.summary())
    assert report.fraction_in_band_and_view >= 0.9, report.summary()
    assert report.followed_ids == (1,), report.summary()
    assert report.stop_delay is not None and report.stop_delay <= 0.5, report.summary()
    assert report.min_distance >= FollowerParams().min_distance
    if position_noise == 0.0:
        reasons = {s.reason for s in run.samples}
        assert "person_in_path" in reasons, "the crossing person should have made the robot wait"
        save_artefact(run, "follower_kinematic_loop.png")


def test_occluding_crossing_does_not_stop_the_robot_when_it_has_room():
    # The crosser passes about 1.5 m ahead of the robot, hiding the target 2 m away: the robot keeps
    # following the prediction (an explained occlusion) instead of stopping.
    people = [WalkingPerson(1, [(2.0, 0.0), (12.0, 0.0)], speed=0.8, start_time=0.0),
              WalkingPerson(2, [(3.5, -3.0), (3.5, 3.0)], speed=1.5, start_time=0.0)]
    params = FollowerParams(initial_target_id=1, follow_distance=2.0)
    run = run_kinematic_loop(people, target_id=1, duration=6.0, follower_params=params,
                             tracker=GroundTruthTracker(people, camera_half_fov_deg=params.camera_half_fov_deg))
    crosser = people[1]
    hidden = [s for s in run.samples
              if hidden_behind(s.robot.point_to_local(*s.target_xy),
                               s.robot.point_to_local(*crosser.position(s.time)), person_radius=0.25)]
    assert len(hidden) >= 3, "the scene should hide the target for a while"
    following = [s for s in run.samples if s.reason == "following"]
    assert len(following) == len(run.samples) - 1  # all but the very first step (no tracks yet)
    assert min(s.linear for s in run.samples[40:]) > 0.5


def test_robot_stops_within_half_a_second_of_the_target_vanishing_at_full_speed():
    people = [WalkingPerson(1, [(1.0, 0.0), (30.0, 0.0)], speed=1.4, start_time=0.0, leave_time=8.0)]
    run = run_kinematic_loop(people, target_id=1, duration=10.0,
                             follower_params=FollowerParams(initial_target_id=1))
    report = evaluate_following(run.samples, leave_time=8.0)
    speed_when_leaving = next(s.linear for s in run.samples if s.time >= 8.0)
    assert speed_when_leaving == pytest.approx(1.4, abs=0.05)
    assert report.stop_delay <= 0.5
    after = [s.reason for s in run.samples if s.time > 8.5]
    assert set(after) <= {"target_vanished", "target_occluded_too_long"}


def test_robot_keeps_its_distance_from_a_person_walking_towards_it():
    # The robot does not reverse by default: it stops, and never drives closer than min_distance.
    people = [WalkingPerson(1, [(3.0, 0.0), (0.0, 0.0)], speed=0.5, start_time=1.0)]
    run = run_kinematic_loop(people, target_id=1, duration=8.0, follower_params=FollowerParams(initial_target_id=1))
    for sample in run.samples:
        distance = math.dist((sample.robot.x, sample.robot.y), sample.target_xy)
        if distance < FollowerParams().min_distance:
            assert sample.linear <= 0.0
    assert any(s.reason == "target_too_close" for s in run.samples)
