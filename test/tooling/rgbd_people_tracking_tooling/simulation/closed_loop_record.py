"""What the closed-loop test records, and the checks on it that follow_metrics does not make (no ROS).

The test node stores three streams, all on the simulated clock (seconds of ROS time):
- status: one StatusSample per ~status message of the follower, with the robot's odometry then;
- truth: the synthetic sensor's ~people per frame, every person's true floor position;
- tracks: the tracker's results per frame.
`follow_samples` turns them into follow_metrics.FollowSample (times from the first frame) for
evaluate_following and plot_top_view; `check_identity` asks whether the track the follower drove
after stayed on the target person, which a constant followed id alone does not show (the tracker
could hand that id to someone else).
"""
import bisect
import json
import math
from dataclasses import asdict, dataclass, field
from typing import Dict, List, Optional, Tuple

from .follow_metrics import FollowSample
from rgbd_people_tracking.follower.geometry import Pose2D


@dataclass(frozen=True)
class StatusSample:
    time: float
    x: float
    y: float
    yaw: float
    linear: float
    angular: float
    followed_id: Optional[int]
    reason: str


@dataclass(frozen=True)
class PositionsAt:
    """Floor positions by id (true people or tracks) at one frame stamp."""
    time: float
    positions: Dict[int, Tuple[float, float]]


@dataclass(frozen=True)
class IdentityReport:
    followed_ids: Tuple[int, ...]      # track ids the follower chose (one when it never changed target)
    frames: int                        # frames with a followed track and the target present
    frames_on_target: int              # ... where that track was within max_error of the target
    worst_error: float                 # m: largest distance from the followed track to the target
    taken_by: Tuple[int, ...]          # people the track was nearest to while off the target (a swap)

    @property
    def fraction_on_target(self):
        return self.frames_on_target / self.frames if self.frames else 0.0

    def summary(self):
        return (f"followed track(s) {list(self.followed_ids)} on the target in {self.frames_on_target}/"
                f"{self.frames} frames (worst error {self.worst_error:.2f} m), nearer someone else: "
                f"{list(self.taken_by) or 'never'}")


@dataclass
class ClosedLoopRecording:
    target_person: int                                   # the scenario id the follower should follow
    status: List[StatusSample] = field(default_factory=list)
    truth: List[PositionsAt] = field(default_factory=list)
    tracks: List[PositionsAt] = field(default_factory=list)
    meta: dict = field(default_factory=dict)             # e.g. the synthetic sensor's summary

    # Derived ---------------------------------------------------------------------------------

    @property
    def origin(self):
        """Stamp of the first frame: time 0 of the samples."""
        if not self.truth:
            raise ValueError("the recording has no ground-truth frame")
        return self.truth[0].time

    def _truth_at(self, t):
        """The newest truth frame at or before t (None before the first)."""
        times = [frame.time for frame in self.truth]
        index = bisect.bisect_right(times, t + 1e-9) - 1
        return self.truth[index] if index >= 0 else None

    def follow_samples(self):
        """FollowSample per status sample from the first frame on; target_xy from the frame shown last."""
        origin = self.origin
        samples = []
        for s in self.status:
            frame = self._truth_at(s.time)
            if frame is None:
                continue
            samples.append(FollowSample(s.time - origin, Pose2D(s.x, s.y, s.yaw),
                                        frame.positions.get(self.target_person), s.linear, s.angular,
                                        s.followed_id, s.reason))
        return samples

    def leave_time(self):
        """Time (from the first frame) of the first frame without the target after frames with it, when
        it never comes back; None when it does not leave."""
        present = [self.target_person in frame.positions for frame in self.truth]
        if not any(present) or present[-1]:
            return None
        last_present = max(i for i, p in enumerate(present) if p)
        return self.truth[last_present + 1].time - self.origin

    def people_paths(self):
        paths = {}
        for frame in self.truth:
            for person_id, xy in frame.positions.items():
                paths.setdefault(person_id, []).append(tuple(xy))
        return paths

    def check_identity(self, max_error=0.5):
        """IdentityReport: in each tracker frame, is the followed track within max_error of the target
        person, and if not, who is it nearest to?"""
        followed = []
        for s in self.status:
            if s.followed_id is not None and s.followed_id not in followed:
                followed.append(s.followed_id)
        truth_by_time = {round(frame.time, 6): frame for frame in self.truth}
        frames = on_target = 0
        worst = 0.0
        taken_by = []
        status_times = [s.time for s in self.status]
        for track_frame in self.tracks:
            truth = truth_by_time.get(round(track_frame.time, 6))
            if truth is None or self.target_person not in truth.positions:
                continue
            index = bisect.bisect_right(status_times, track_frame.time + 1e-9) - 1
            # The id the follower followed when this frame came (its next status, if it had none yet).
            status = self.status[max(index, 0)] if self.status else None
            if status is None or status.followed_id is None or status.followed_id not in track_frame.positions:
                continue
            tx, ty = track_frame.positions[status.followed_id]
            distances = {pid: math.hypot(px - tx, py - ty) for pid, (px, py) in truth.positions.items()}
            nearest = min(distances, key=distances.get)
            error = distances[self.target_person]
            frames += 1
            worst = max(worst, error)
            if error <= max_error:
                on_target += 1
            elif nearest != self.target_person and nearest not in taken_by:
                taken_by.append(nearest)
        return IdentityReport(tuple(followed), frames, on_target, worst, tuple(taken_by))

    # Files -----------------------------------------------------------------------------------

    def to_json(self):
        def positions(items):
            return [{"time": p.time, "positions": {str(k): list(v) for k, v in p.positions.items()}} for p in items]
        return json.dumps({"target_person": self.target_person, "meta": self.meta,
                           "status": [asdict(s) for s in self.status],
                           "truth": positions(self.truth), "tracks": positions(self.tracks)})

    @classmethod
    def from_json(cls, text):
        data = json.loads(text)

        def positions(items):
            return [PositionsAt(p["time"], {int(k): tuple(v) for k, v in p["positions"].items()}) for p in items]
        return cls(data["target_person"], [StatusSample(**s) for s in data["status"]], positions(data["truth"]),
                   positions(data["tracks"]), data.get("meta", {}))
