"""The synthetic sensor's parts without ROS: when frames are due, how the clock gets there, and the
true state of every person it publishes beside the frames.

The sensor owns /clock and runs in lock step with the pipeline: it publishes frame k stamped
`frame_stamp_ns(k)`, waits until the tracker has answered it, then walks the clock to the next frame
in steps no longer than `max_step`, so nodes that act on simulated time (the follower at 20 Hz, the
simulated base at its rate) see a clock that moves smoothly and never runs ahead of the tracks.
"""
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class PersonState:
    """Where one scenario person is at one time: fixed frame, metres and m/s."""
    id: int
    x: float
    y: float
    vx: float
    vy: float
    visibility: float      # largest fraction of the body seen by any sensor this frame; 0 when out of view
    in_view: bool          # the body projects into some sensor's image (hidden or not)


STAMP_RESOLUTION_NS = 1000  # frame stamps are whole microseconds: PCL clouds keep stamps in microseconds


class LockstepClock:
    """Frame stamps and clock steps, in integer nanoseconds of ROS time.

    `origin_ns` is the stamp of frame 0 (scenario time 0); frame k is at origin + k / rate, rounded to
    a whole microsecond so that a stamp survives the trip through PCL's point cloud header unchanged
    (the tracker's answer then carries exactly the frame's stamp).
    """

    def __init__(self, origin_ns, rate, max_step):
        if not (math.isfinite(rate) and rate > 0):
            raise ValueError(f'frame rate must be > 0, got {rate!r}')
        if not (math.isfinite(max_step) and max_step > 0):
            raise ValueError(f'clock step must be > 0, got {max_step!r}')
        self.origin_ns = _round_to_resolution(origin_ns)
        self.rate = float(rate)
        self.max_step_ns = max(1, int(round(max_step * 1e9)))

    def scenario_time(self, k):
        return k / self.rate

    def frame_stamp_ns(self, k):
        return self.origin_ns + _round_to_resolution(k * 1e9 / self.rate)

    def steps(self, start_ns, end_ns):
        """Clock values after `start_ns` up to `end_ns` (included), evenly spaced (to the nanosecond),
        none more than the maximum step apart."""
        if end_ns <= start_ns:
            return []
        count = -(-(end_ns - start_ns) // self.max_step_ns)
        return [start_ns + (end_ns - start_ns) * (i + 1) // count for i in range(count)]


def _round_to_resolution(ns):
    return int(round(ns / STAMP_RESOLUTION_NS)) * STAMP_RESOLUTION_NS


def people_states(scene, t, frames):
    """PersonState of every person in the scene at scenario time t (in view or not), with what the
    rendered `frames` (one per sensor) saw of them."""
    seen = {}
    for frame in frames:
        for truth in frame.people:
            seen[truth.id] = max(seen.get(truth.id, 0.0), truth.visibility)
    states = []
    for person in scene.people:
        state = person.path.state(t)
        if not state.exists:
            continue
        vx, vy = person.path.velocity(t)
        states.append(PersonState(person.id, state.x, state.y, vx, vy, seen.get(person.id, 0.0),
                                  person.id in seen))
    return states
