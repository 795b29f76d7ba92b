"""How well a run followed its target: the pass criteria of the closed-loop test, and its plot.

A run is a list of FollowSample, one per control step (or per odometry message), holding the robot's
pose, the target's true position, the robot's velocity and what the follower said it was doing.
"""
import math
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

from rgbd_people_tracking.follower.geometry import Pose2D


@dataclass(frozen=True)
class FollowSample:
    time: float
    robot: Pose2D
    target_xy: Optional[Tuple[float, float]]  # true target position, fixed frame; None once it has left
    linear: float                              # robot velocity (m/s, rad/s)
    angular: float
    followed_id: Optional[int] = None          # the follower's target_id at this time
    reason: str = ""                           # the follower's StopReason value


@dataclass(frozen=True)
class FollowReport:
    samples: int                       # samples with the target present (after from_time)
    fraction_in_band: float            # distance within the band
    fraction_in_view: float            # |bearing| within the camera's half field of view
    fraction_in_band_and_view: float
    min_distance: float
    max_distance: float
    followed_ids: Tuple[int, ...]      # every id the follower followed: one element when it never swapped
    stop_delay: Optional[float]        # s from the target leaving until the robot stood still for good

    def summary(self):
        delay = "n/a" if self.stop_delay is None else f"{self.stop_delay:.2f} s"
        return (f"{self.samples} samples: distance in band {100 * self.fraction_in_band:.1f} %, in view "
                f"{100 * self.fraction_in_view:.1f} %, both {100 * self.fraction_in_band_and_view:.1f} %, "
                f"distance {self.min_distance:.2f}..{self.max_distance:.2f} m, ids followed "
                f"{list(self.followed_ids)}, stop delay {delay}")


def evaluate_following(samples: Sequence[FollowSample], band=(0.7, 1.5), half_fov_deg=28.5,
                       from_time=-math.inf, leave_time=None, still_speed=0.01, camera_xy=(0.0, 0.0)):
    """FollowReport over `samples` (time-ordered). The fractions count samples at or after from_time
    with the target present; stop_delay needs leave_time (when the target left for good). The distance
    is from the robot's centre, the view from the camera at camera_xy (robot frame, looking ahead)."""
    present = [s for s in samples if s.time >= from_time and s.target_xy is not None
               and (leave_time is None or s.time < leave_time)]
    if not present:
        raise ValueError("no sample with the target present: nothing to evaluate")
    half_fov = math.radians(half_fov_deg)
    in_band = in_view = both = 0
    distances = []
    for s in present:
        x, y = s.robot.point_to_local(*s.target_xy)
        d = math.hypot(x, y)
        distances.append(d)
        b = band[0] <= d <= band[1]
        x_cam, y_cam = x - camera_xy[0], y - camera_xy[1]
        v = x_cam > 0.0 and abs(math.atan2(y_cam, x_cam)) <= half_fov
        in_band += b
        in_view += v
        both += b and v
    followed = []
    for s in samples:
        if s.followed_id is not None and s.followed_id not in followed:
            followed.append(s.followed_id)
    stop_delay = None
    if leave_time is not None:
        after = [s for s in samples if s.time >= leave_time]
        still = [abs(s.linear) <= still_speed and abs(s.angular) <= still_speed for s in after]
        if after and still[-1]:
            first_still_for_good = len(still)
            while first_still_for_good > 0 and still[first_still_for_good - 1]:
                first_still_for_good -= 1
            stop_delay = after[first_still_for_good].time - leave_time
    n = len(present)
    return FollowReport(n, in_band / n, in_view / n, both / n, min(distances), max(distances),
                        tuple(followed), stop_delay)


def plot_top_view(path, samples, people_paths=None, title="", target_id=None, leash_every=2.0):
    """Writes a top view (fixed frame, metres) of the robot's path and the people's paths to `path`.

    people_paths: {id: [(x, y), ...]}; the target (target_id) is drawn thicker, ending in a dot where it
    left. Grey lines join the robot to the target every `leash_every` seconds.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(7, 6))
    for person_id, points in sorted((people_paths or {}).items()):
        xs, ys = zip(*points)
        is_target = person_id == target_id
        axes.plot(xs, ys, "-", lw=2.5 if is_target else 1.0,
                  label=f"person {person_id}" + (" (target)" if is_target else ""))
        axes.plot(xs[-1], ys[-1], "o", color=axes.lines[-1].get_color())
    rx = [s.robot.x for s in samples]
    ry = [s.robot.y for s in samples]
    axes.plot(rx, ry, "k--", lw=1.5, label="robot")
    # Every leash_every seconds: a grey line from the robot to the target, with the time.
    next_leash = samples[0].time if samples else 0.0
    for s in samples:
        if s.time + 1e-9 < next_leash or s.target_xy is None:
            continue
        next_leash = s.time + leash_every
        axes.plot([s.robot.x, s.target_xy[0]], [s.robot.y, s.target_xy[1]], "-", color="0.6", lw=0.8)
        axes.plot(s.robot.x, s.robot.y, "k.", ms=5)
        axes.annotate(f"{s.time:.0f} s", (s.robot.x, s.robot.y), textcoords="offset points", xytext=(3, -10),
                      fontsize=7, color="0.3")
    axes.set_aspect("equal")
    axes.set_xlabel("x (m)")
    axes.set_ylabel("y (m)")
    axes.grid(True, alpha=0.3)
    axes.legend(loc="best", fontsize=8)
    axes.set_title(title)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
