"""Scripted people and an idealised tracker, for testing the follower without the vision pipeline.

`WalkingPerson` walks a polyline at constant speed. `GroundTruthTracker` turns them into what the
real tracker would publish for a robot at a given pose: VISIBLE when inside the camera's view and not
hidden behind someone nearer, OCCLUDED (predicted at constant velocity) otherwise, deleted after
`delete_after` seconds unseen (also after the person has left the scene: a tracker cannot tell).
"""
import math
from dataclasses import dataclass, field
from typing import Optional, Sequence, Tuple

from rgbd_people_tracking.follower.tracks import TrackedPerson, TrackState


@dataclass
class WalkingPerson:
    track_id: int
    waypoints: Sequence[Tuple[float, float]]   # fixed-frame (x, y), metres
    speed: float = 1.0                         # m/s along the polyline
    start_time: float = 0.0                    # s: stands at the first waypoint before this
    leave_time: Optional[float] = None         # s: gone from the scene from this time on

    def __post_init__(self):
        if len(self.waypoints) < 1:
            raise ValueError(f"person {self.track_id}: needs at least one waypoint")
        if not self.speed > 0:
            raise ValueError(f"person {self.track_id}: speed must be > 0, got {self.speed}")
        self._lengths = [math.dist(a, b) for a, b in zip(self.waypoints, self.waypoints[1:])]

    def present(self, t):
        return self.leave_time is None or t < self.leave_time

    def _walked(self, t):
        return max(0.0, t - self.start_time) * self.speed

    def position(self, t):
        remaining = self._walked(t)
        for (ax, ay), (bx, by), length in zip(self.waypoints, self.waypoints[1:], self._lengths):
            if remaining <= length and length > 0:
                f = remaining / length
                return ax + f * (bx - ax), ay + f * (by - ay)
            remaining -= length
        return tuple(self.waypoints[-1])

    def velocity(self, t):
        if t < self.start_time:
            return 0.0, 0.0
        remaining = self._walked(t)
        for (ax, ay), (bx, by), length in zip(self.waypoints, self.waypoints[1:], self._lengths):
            if remaining < length:
                return self.speed * (bx - ax) / length, self.speed * (by - ay) / length
            remaining -= length
        return 0.0, 0.0


def hidden_behind(target_xy, other_xy, person_radius):
    """True when a person at other_xy (robot frame) hides one at target_xy from the robot's camera."""
    d = math.hypot(*target_xy)
    if d <= 0.0:
        return False
    ux, uy = target_xy[0] / d, target_xy[1] / d
    along = other_xy[0] * ux + other_xy[1] * uy
    across = abs(-other_xy[0] * uy + other_xy[1] * ux)
    return 0.0 < along < d and across < 2.0 * person_radius


@dataclass
class GroundTruthTracker:
    people: Sequence[WalkingPerson]
    camera_half_fov_deg: float = 28.5
    max_range: float = 8.0
    person_radius: float = 0.25
    delete_after: float = 3.0
    _last_seen: dict = field(default_factory=dict)   # id -> (time, x, y, vx, vy) when last detected

    def tracks(self, t, robot_pose):
        """The TrackedPerson list a tracker would publish at time t for a robot at robot_pose."""
        present = [p for p in self.people if p.present(t)]
        local = {p.track_id: robot_pose.point_to_local(*p.position(t)) for p in present}
        half_fov = math.radians(self.camera_half_fov_deg)
        result = []
        for person in self.people:
            px, py = person.position(t)
            vx, vy = person.velocity(t)
            detected = False
            if person.present(t):
                x, y = local[person.track_id]
                in_view = x > 0.0 and abs(math.atan2(y, x)) <= half_fov and math.hypot(x, y) <= self.max_range
                hidden = any(hidden_behind((x, y), local[o.track_id], self.person_radius)
                             for o in present if o.track_id != person.track_id)
                detected = in_view and not hidden
            if detected:
                self._last_seen[person.track_id] = (t, px, py, vx, vy)
                result.append(TrackedPerson(person.track_id, TrackState.VISIBLE, px, py, vx, vy, 0.0))
                continue
            seen = self._last_seen.get(person.track_id)
            if seen is None or t - seen[0] > self.delete_after:
                continue
            seen_t, sx, sy, svx, svy = seen
            dt = t - seen_t
            result.append(TrackedPerson(person.track_id, TrackState.OCCLUDED, sx + svx * dt, sy + svy * dt,
                                        svx, svy, dt))
        return result


@dataclass(frozen=True)
class Scene:
    """Scripted people, which of them is the target, when it leaves for good, and how long to run."""
    people: Tuple[WalkingPerson, ...]
    target_id: int
    target_leaves: Optional[float]
    duration: float


def corridor_scene():
    """The target walks down a corridor and turns left; one person walks beside it, one crosses
    between it and the robot (starting at the odom origin facing +x), one comes the other way and
    cuts the corner; at 16 s the target vanishes in mid-stride."""
    return Scene(people=(
        WalkingPerson(1, [(1.5, 0.0), (12.0, 0.0), (12.0, 8.0)], speed=1.0, start_time=1.0, leave_time=16.0),
        WalkingPerson(2, [(1.5, 0.7), (12.7, 0.7), (16.0, 0.7)], speed=1.0, start_time=1.0),
        WalkingPerson(3, [(6.0, -2.5), (6.0, 2.5)], speed=1.2, start_time=3.8),
        WalkingPerson(4, [(15.0, -0.8), (12.5, -0.8), (10.5, 3.0)], speed=1.0, start_time=7.0),
    ), target_id=1, target_leaves=16.0, duration=19.0)


def straight_scene():
    """One person walks away from the robot at 0.8 m/s for 4 s and vanishes; a second stands aside."""
    return Scene(people=(
        WalkingPerson(1, [(1.5, 0.0), (10.0, 0.0)], speed=0.8, start_time=1.0, leave_time=5.0),
        WalkingPerson(2, [(2.0, 1.5)], speed=1.0),
    ), target_id=1, target_leaves=5.0, duration=6.5)


SCENES = {"corridor": corridor_scene, "straight": straight_scene}
