"""Timed paths on the floor: waypoints walked at given speeds, with waits and optional curves.

A path is a polyline through its waypoints (or a centripetal Catmull-Rom spline through them when
`curve` is set), walked from `start_time` on: the walker waits `wait` seconds at a waypoint, then
walks to the next one at that waypoint's `speed`. `state(t)` gives where the walker is, which way
it faces, how fast it goes and how far it has walked (which drives the gait phase).
"""
import math
from dataclasses import dataclass

import numpy as np

GAIT_RAMP_SECONDS = 0.4     # the gait swings up (and down) over this time when starting (stopping)
HEADING_LOOKAHEAD = 0.2     # metres each side of the walker used to smooth its heading at corners


@dataclass
class Waypoint:
    x: float
    y: float
    wait: float = 0.0           # seconds standing here before walking on
    speed: float = 1.0          # m/s on the leg that leaves this waypoint


@dataclass
class PathState:
    exists: bool
    x: float
    y: float
    heading: float              # radians, direction the walker faces (about z)
    speed: float                # m/s along the path
    walked: float               # metres walked since the start (gait phase)
    gait_amplitude: float       # 0 standing .. 1 full stride


def _catmull_rom(points, samples_per_leg=24):
    """Centripetal Catmull-Rom through `points`; returns the dense polyline and, per waypoint,
    the index of its sample."""
    pts = np.asarray(points, dtype=float)
    padded = np.vstack([2 * pts[0] - pts[1], pts, 2 * pts[-1] - pts[-2]])
    dense, knots = [pts[0]], [0]
    for i in range(1, len(padded) - 2):
        p0, p1, p2, p3 = padded[i - 1:i + 3]
        t0 = 0.0
        t1 = t0 + max(np.linalg.norm(p1 - p0), 1e-6) ** 0.5
        t2 = t1 + max(np.linalg.norm(p2 - p1), 1e-6) ** 0.5
        t3 = t2 + max(np.linalg.norm(p3 - p2), 1e-6) ** 0.5
        for t in np.linspace(t1, t2, samples_per_leg + 1)[1:]:
            a1 = (t1 - t) / (t1 - t0) * p0 + (t - t0) / (t1 - t0) * p1
            a2 = (t2 - t) / (t2 - t1) * p1 + (t - t1) / (t2 - t1) * p2
            a3 = (t3 - t) / (t3 - t2) * p2 + (t - t2) / (t3 - t2) * p3
            b1 = (t2 - t) / (t2 - t0) * a1 + (t - t0) / (t2 - t0) * a2
            b2 = (t3 - t) / (t3 - t1) * a2 + (t - t1) / (t3 - t1) * a3
            dense.append((t2 - t) / (t2 - t1) * b1 + (t - t1) / (t2 - t1) * b2)
        knots.append(len(dense) - 1)
    return np.array(dense), knots


class TimedPath:
    def __init__(self, waypoints, start_time=0.0, curve=False, vanish=False, facing=None):
        if not waypoints:
            raise ValueError('a path needs at least one waypoint')
        self.waypoints = list(waypoints)
        self.start_time = float(start_time)
        self.vanish = vanish
        points = [(w.x, w.y) for w in self.waypoints]
        if len(points) == 1:
            dense, knots = np.array(points, dtype=float), [0]
        elif curve and len(points) > 2:
            dense, knots = _catmull_rom(points)
        else:
            dense, knots = np.array(points, dtype=float), list(range(len(points)))
        steps = np.linalg.norm(np.diff(dense, axis=0), axis=1) if len(dense) > 1 else np.zeros(0)
        self.polyline = dense
        self.arc = np.concatenate([[0.0], np.cumsum(steps)])
        self.length = float(self.arc[-1])
        waypoint_arc = [self.arc[k] for k in knots]
        # time -> arc length knots: wait at each waypoint, then walk the leg at its speed
        times, arcs, moving = [self.start_time], [0.0], []
        for i, waypoint in enumerate(self.waypoints):
            if waypoint.wait > 0.0:
                times.append(times[-1] + waypoint.wait)
                arcs.append(waypoint_arc[i])
                moving.append(False)
            if i + 1 < len(self.waypoints):
                leg = waypoint_arc[i + 1] - waypoint_arc[i]
                if leg > 0.0:
                    times.append(times[-1] + leg / waypoint.speed)
                    arcs.append(waypoint_arc[i + 1])
                    moving.append(True)
        self.times = np.array(times)
        self.arcs = np.array(arcs)
        self.moving = moving
        self.end_time = float(self.times[-1])
        if facing is not None:
            self.rest_heading = facing
        elif len(dense) > 1:
            first = dense[1] - dense[0]
            self.rest_heading = math.atan2(first[1], first[0])
        else:
            self.rest_heading = 0.0
        # runs of consecutive walking segments: the gait ramps at their ends only
        self.walk_runs = []
        for index, is_moving in enumerate(moving):
            t0, t1 = self.times[index], self.times[index + 1]
            if is_moving and self.walk_runs and index > 0 and moving[index - 1]:
                self.walk_runs[-1][1] = t1
            elif is_moving:
                self.walk_runs.append([t0, t1])

    def position_at_arc(self, s):
        s = min(max(s, 0.0), self.length)
        x = np.interp(s, self.arc, self.polyline[:, 0])
        y = np.interp(s, self.arc, self.polyline[:, 1])
        return float(x), float(y)

    def heading_at_arc(self, s):
        if self.length <= 0.0:
            return self.rest_heading
        ahead = self.position_at_arc(s + HEADING_LOOKAHEAD)
        behind = self.position_at_arc(s - HEADING_LOOKAHEAD)
        dx, dy = ahead[0] - behind[0], ahead[1] - behind[1]
        if dx * dx + dy * dy < 1e-12:
            return self.rest_heading
        return math.atan2(dy, dx)

    def state(self, t):
        exists = t >= self.start_time and not (self.vanish and t > self.end_time)
        s = float(np.interp(t, self.times, self.arcs))
        x, y = self.position_at_arc(s)
        speed = 0.0
        segment = int(np.searchsorted(self.times, t, side='right')) - 1
        if 0 <= segment < len(self.moving) and self.moving[segment]:
            speed = (self.arcs[segment + 1] - self.arcs[segment]) / \
                (self.times[segment + 1] - self.times[segment])
        amplitude = 0.0
        for run_start, run_end in self.walk_runs:
            if run_start <= t <= run_end:
                ramp = min(t - run_start, run_end - t) / GAIT_RAMP_SECONDS
                amplitude = min(1.0, ramp) * float(np.clip(speed / 1.2, 0.35, 1.0))
                break
        heading = self.heading_at_arc(s) if self.length > 0.0 else self.rest_heading
        if speed == 0.0 and self.length > 0.0 and s >= self.length:
            heading = self.heading_at_arc(self.length)
        return PathState(exists, x, y, heading, speed, s, amplitude)

    def velocity(self, t, dt=1e-2):
        """Floor velocity (vx, vy) by central difference, m/s."""
        a, b = self.state(t - dt), self.state(t + dt)
        return (b.x - a.x) / (2 * dt), (b.y - a.y) / (2 * dt)
