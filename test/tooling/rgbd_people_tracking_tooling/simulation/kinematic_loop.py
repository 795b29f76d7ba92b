"""The follower, the simulated base and an idealised tracker in one loop on one clock, without ROS.

This is the closed-loop test with the vision pipeline replaced by GroundTruthTracker: it checks the
control law, its limits and the stop conditions against walking people in a few milliseconds, and
is the reference the full closed loop (renderer, detector, tracker) is compared with.
Tracks come at `tracker_rate` with `latency` and optional noise; the follower runs at its own rate.
"""
import random
from dataclasses import dataclass

from .diff_drive import DiffDriveParams, DiffDriveSimulator
from .follow_metrics import FollowSample
from rgbd_people_tracking.follower.geometry import Pose2D
from rgbd_people_tracking.follower.params import FollowerParams
from rgbd_people_tracking.follower.person_follower import PersonFollower
from .scripted_people import GroundTruthTracker
from rgbd_people_tracking.follower.tracks import TrackedPerson

TICK = 1.0 / 600.0  # s: the loop's clock resolution; every rate below should divide 600 Hz


@dataclass(frozen=True)
class KinematicRun:
    samples: list            # FollowSample per control step (target = target_id's true position)
    people_paths: dict       # id -> [(x, y)] at each control step while present


def run_kinematic_loop(people, target_id, duration, follower_params=None, base_params=None,
                       robot_start=Pose2D(), tracker_rate=30.0, latency=0.05, position_noise=0.0,
                       velocity_noise=0.0, seed=0, tracker=None):
    """Runs the loop for `duration` seconds. `target_id` is the person the test expects to be followed
    (for the samples' target position); the follower itself starts from follower_params.initial_target_id."""
    params = follower_params or FollowerParams()
    follower = PersonFollower(params)
    base = DiffDriveSimulator(base_params or DiffDriveParams(), start_time=0.0, initial_pose=robot_start)
    tracker = tracker or GroundTruthTracker(people, camera_half_fov_deg=params.camera_half_fov_deg)
    rng = random.Random(seed)
    tracker_every = max(1, round(1.0 / (tracker_rate * TICK)))
    control_every = max(1, round(1.0 / (params.rate * TICK)))
    by_id = {p.track_id: p for p in people}
    pending = []  # (deliver_time, stamp, tracks)
    samples, paths = [], {p.track_id: [] for p in people}
    for tick in range(int(round(duration / TICK)) + 1):
        now = tick * TICK
        if tick % tracker_every == 0:
            tracks = [_noisy(t, rng, position_noise, velocity_noise)
                      for t in tracker.tracks(now, base.advance(now))]
            pending.append((now + latency, now, tracks))
        while pending and pending[0][0] <= now + 1e-12:
            _, stamp, tracks = pending.pop(0)
            follower.on_tracks(stamp, now, "odom", tracks)
        if tick % control_every == 0:
            pose = base.advance(now)
            output = follower.step(now, pose)
            base.set_command(output.command.linear, output.command.angular, now)
            target = by_id.get(target_id)
            target_xy = target.position(now) if target is not None and target.present(now) else None
            samples.append(FollowSample(now, pose, target_xy, base.linear, base.angular,
                                        output.target_id, output.reason.value))
            for person in people:
                if person.present(now):
                    paths[person.track_id].append(person.position(now))
    return KinematicRun(samples, {k: v for k, v in paths.items() if v})


def _noisy(track, rng, position_noise, velocity_noise):
    if position_noise <= 0 and velocity_noise <= 0:
        return track
    return TrackedPerson(track.track_id, track.state,
                         track.x + rng.gauss(0.0, position_noise), track.y + rng.gauss(0.0, position_noise),
                         track.vx + rng.gauss(0.0, velocity_noise), track.vy + rng.gauss(0.0, velocity_noise),
                         track.time_since_detection)
