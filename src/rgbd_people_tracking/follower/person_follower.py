"""The person follower without ROS: tracks and the robot pose in, a velocity command and a status out.

All times are seconds on the clock the caller uses (ROS time, simulated or not); nothing here reads a
clock. The node calls `on_tracks` for each TrackArray, `request_target` when asked for another target,
and `step` at its control rate with the robot pose in the tracks' fixed frame.
"""
import json
import math
from dataclasses import dataclass
from typing import NamedTuple, Optional

from .control_law import AccelerationLimiter, VelocityCommand, desired_velocity, limit_velocity
from .params import FollowerParams
from .stop_conditions import STEERING_ALLOWED, StopReason, explain_missed_detections, people_in_path
from .target_selection import NEAREST_IN_FRONT, TargetSelector
from .tracks import PersonInRobotFrame, TrackState, predict_into_robot_frame


@dataclass(frozen=True)
class FollowerOutput:
    command: VelocityCommand
    reason: StopReason
    detail: str
    mode: str                                 # "id", "nearest" or "idle"
    target_id: Optional[int]                  # the id being followed (None: none chosen)
    target: Optional[PersonInRobotFrame]      # where the follower believes the target is
    changed: bool                             # reason or target differ from the previous step
    time: float = 0.0                         # the `now` of the step that gave it

    @property
    def stopped(self):
        return self.reason != StopReason.FOLLOWING

    def status_text(self):
        """One line of JSON for ~status; `reason` is a StopReason value."""
        status = {
            "state": "stopped" if self.stopped else "following",
            "reason": self.reason.value,
            "detail": self.detail,
            "mode": self.mode,
            "target_id": self.target_id,
            "distance": round(self.target.distance, 3) if self.target else None,
            "bearing_deg": round(math.degrees(self.target.bearing), 1) if self.target else None,
            "linear": round(self.command.linear, 3),
            "angular": round(self.command.angular, 3),
            "time": self.time,
        }
        return json.dumps(status, sort_keys=True)

    def log_text(self):
        if not self.stopped:
            return f"following track {self.target_id}"
        return f"stopped ({self.reason.value}): {self.detail}"


class _Assessment(NamedTuple):
    reason: StopReason
    detail: str
    target: Optional[PersonInRobotFrame] = None
    forward_gap: float = 0.0           # m the robot may still drive toward the target or a person in its path
    speed_limit: float = math.inf      # m/s, extra cap on forward speed


class PersonFollower:
    def __init__(self, params=None):
        self.params = params or FollowerParams()
        self.selector = TargetSelector(self.params, self.params.initial_target_id)
        self._limiter = AccelerationLimiter(self.params)
        self._last_step_time = None
        self._previous_state = None
        self._clear_tracks()
        self._jump_detail = None        # set while waiting for fresh tracks after a time jump

    # Inputs ------------------------------------------------------------------------------------

    @property
    def tracks_frame(self):
        """Frame of the newest accepted track message (None before the first one)."""
        return self._tracks_frame

    def request_target(self, target_id):
        """Follow `target_id` from now on: >= 0 an id, -1 the nearest person in front, < -1 nobody."""
        self.selector.request(target_id)

    def on_tracks(self, stamp, receive_time, frame_id, people):
        """Stores a TrackArray (`people`: TrackedPerson in `frame_id`) stamped `stamp`, received at
        `receive_time`. Returns None when accepted, else why the message was ignored."""
        threshold = self.params.clock_jump_threshold
        if stamp - receive_time > threshold:
            return (f"track message stamped {stamp - receive_time:.2f} s in the future "
                    "(from before a clock reset?)")
        if self._tracks_stamp is not None and stamp < self._tracks_stamp:
            if self._tracks_stamp - stamp <= threshold:
                return f"track message {self._tracks_stamp - stamp:.3f} s older than the previous one"
            # This message starts the new time line; the next one ends the CLOCK_JUMP stop.
            self._reset_after_time_jump(
                f"track time went back by {self._tracks_stamp - stamp:.2f} s (tracker reset?)")
        elif self._jump_detail is not None:
            self._jump_detail = None
        self._tracks = list(people)
        self._tracks_stamp = stamp
        self._tracks_receive_time = receive_time
        self._tracks_frame = frame_id
        occluded_since = {}
        for person in self._tracks:
            if person.state == TrackState.OCCLUDED:
                occluded_since[person.track_id] = self._occluded_since.get(person.track_id, stamp)
        self._occluded_since = occluded_since
        return None

    # Control -----------------------------------------------------------------------------------

    def step(self, now, robot_pose, robot_pose_stamp=None):
        """The command for time `now`, with `robot_pose` (Pose2D of the base in the tracks' frame,
        or None if unknown) observed at `robot_pose_stamp` (None: at `now`)."""
        if self._last_step_time is not None:
            dt = now - self._last_step_time
            if dt < 0.0 or dt > self.params.clock_jump_threshold:
                direction = "back" if dt < 0.0 else "forward"
                self._reset_after_time_jump(f"clock jumped {direction} by {abs(dt):.2f} s")
                self._last_step_time = now
                return self._output(VelocityCommand(), StopReason.CLOCK_JUMP, self._jump_detail, None)
        else:
            dt = 0.0
        self._last_step_time = now

        assessment = self._assess(now, robot_pose, robot_pose_stamp)
        if assessment.reason in STEERING_ALLOWED:
            desired = limit_velocity(desired_velocity(assessment.target, self.params), self.params,
                                     assessment.forward_gap)
            desired = VelocityCommand(min(desired.linear, assessment.speed_limit), desired.angular)
        else:
            desired = VelocityCommand()
        return self._output(self._limiter.apply(desired, dt), assessment.reason, assessment.detail,
                            assessment.target)

    # Internals ---------------------------------------------------------------------------------

    def _clear_tracks(self):
        self._tracks = []
        self._tracks_stamp = None
        self._tracks_receive_time = None
        self._tracks_frame = None
        self._occluded_since = {}

    def _reset_after_time_jump(self, detail):
        """Forget everything tied to the old time line. A lock-on in nearest mode is dropped (ids may
        be reused after a tracker reset); an explicitly requested id is kept."""
        self._clear_tracks()
        self._limiter.reset()
        self.selector.request(self.selector.requested_id)
        self._jump_detail = detail + "; waiting for fresh tracks"

    def _assess(self, now, robot_pose, robot_pose_stamp):
        """What the follower should do at `now`: an _Assessment."""
        p = self.params
        if self._jump_detail is not None:
            return _Assessment(StopReason.CLOCK_JUMP, self._jump_detail)
        if self.selector.mode == "idle":
            return _Assessment(StopReason.IDLE, f"target id {self.selector.requested_id} means follow nobody")
        if self._tracks_stamp is None:
            return _Assessment(StopReason.TRACKS_STALE, "no track message received yet")
        age = max(now - self._tracks_stamp, now - self._tracks_receive_time)
        if age > p.stale_timeout:
            return _Assessment(StopReason.TRACKS_STALE, f"newest track message is {age:.2f} s old")
        if robot_pose is None:
            return _Assessment(StopReason.ROBOT_POSE_UNAVAILABLE,
                               f"no transform from {self._tracks_frame} to {p.base_frame}")
        if robot_pose_stamp is not None and now - robot_pose_stamp > p.robot_pose_timeout:
            return _Assessment(StopReason.ROBOT_POSE_UNAVAILABLE,
                               f"newest {self._tracks_frame} -> {p.base_frame} transform is "
                               f"{now - robot_pose_stamp:.2f} s old")

        prediction_time = min(max(now - self._tracks_stamp, 0.0), p.max_prediction_time)
        people = [predict_into_robot_frame(person, robot_pose, prediction_time) for person in self._tracks]
        target = self.selector.update(people)
        target_id = self.selector.target_id
        if target is None:
            if target_id is None:
                return _Assessment(StopReason.NO_TARGET,
                                   f"nobody visible in front (within {p.acquire_max_distance:g} m and "
                                   f"{p.acquire_half_angle_deg:g} deg)")
            if self.selector.target_seen:
                return _Assessment(StopReason.TARGET_LOST, f"track {target_id} is no longer in the tracker's results")
            return _Assessment(StopReason.TARGET_NOT_SEEN, f"track {target_id} is not in the tracker's results")
        if target.state == TrackState.NEW:
            return _Assessment(StopReason.TARGET_NOT_CONFIRMED, f"track {target_id} is not confirmed yet", target)

        others = [person for person in people if person.track_id != target_id]
        undetected = self._time_undetected(target, now)
        if undetected > p.occlusion_timeout:
            return _Assessment(StopReason.TARGET_OCCLUDED_TOO_LONG,
                               f"track {target_id} not detected for {undetected:.2f} s", target)
        speed_limit = math.inf
        if undetected > 0.0 and explain_missed_detections(target, others, p) is None:
            if undetected > p.vanish_timeout:
                return _Assessment(StopReason.TARGET_VANISHED,
                                   f"track {target_id} not detected for {undetected:.2f} s with nobody in "
                                   "front of it, in the camera's view", target)
            # Slow down while unexplained misses last, so that a target gone for good has the robot
            # standing when vanish_timeout expires rather than braking only then.
            speed_limit = p.max_linear_speed * (1.0 - undetected / p.vanish_timeout)

        forward_gap = target.distance - p.min_distance
        if forward_gap <= 0.0:
            return _Assessment(StopReason.TARGET_TOO_CLOSE,
                               f"track {target_id} is {target.distance:.2f} m away (minimum {p.min_distance:g} m)",
                               target, forward_gap, speed_limit)
        if p.stop_for_people_in_path:
            for blocker in people_in_path(others, p):
                gap = blocker.x - p.min_distance
                if gap <= 0.0:
                    return _Assessment(StopReason.PERSON_IN_PATH,
                                       f"track {blocker.track_id} is {blocker.x:.2f} m ahead in the robot's path",
                                       target, gap, speed_limit)
                forward_gap = min(forward_gap, gap)
        detail = f"slowing: not detected for {undetected:.2f} s" if speed_limit < math.inf else ""
        return _Assessment(StopReason.FOLLOWING, detail, target, forward_gap, speed_limit)

    def _time_undetected(self, target, now):
        """Seconds since the target was last detected, at time `now`."""
        message_age = max(now - self._tracks_stamp, 0.0)
        from_tracker = 0.0
        if target.state == TrackState.OCCLUDED or target.time_since_detection > 0.0:
            from_tracker = target.time_since_detection + message_age
        # Our own timer, in case the tracker leaves time_since_detection at zero while occluded.
        since = self._occluded_since.get(target.track_id)
        from_state = now - since if since is not None else 0.0
        return max(from_tracker, from_state)

    def _output(self, command, reason, detail, target):
        state = (reason, self.selector.target_id)
        changed = state != self._previous_state
        self._previous_state = state
        return FollowerOutput(command, reason, detail, self.selector.mode, self.selector.target_id,
                              target, changed, self._last_step_time)


__all__ = ["FollowerOutput", "PersonFollower", "NEAREST_IN_FRONT"]
