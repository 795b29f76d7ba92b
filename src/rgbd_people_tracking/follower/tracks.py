"""The follower's view of the tracker's output, free of ROS message types.

`TrackedPerson` mirrors the fields of rgbd_people_tracking/Track the follower uses, in the fixed frame
of the TrackArray; `PersonInRobotFrame` is the same person predicted to the control time and seen
from the robot (base_link: x forward, y left).
"""
import enum
import math
from dataclasses import dataclass

# Beyond these a number is not a person but a corrupt message; refusing it here keeps the control
# law's arithmetic (x + vx * t, hypot, atan2) far from overflow.
MAX_ABS_POSITION = 1.0e5      # m from the fixed frame's origin
MAX_SPEED = 50.0              # m/s, per velocity component
MAX_TIME_SINCE_DETECTION = 1.0e6  # s
MAX_ABS_COVARIANCE = 1.0e9    # any element of the 4x4 state covariance

_LIMITS = {"x": MAX_ABS_POSITION, "y": MAX_ABS_POSITION, "vx": MAX_SPEED, "vy": MAX_SPEED,
           "time_since_detection": MAX_TIME_SINCE_DETECTION}


class TrackState(enum.IntEnum):
    """Values of Track.state (msg/Track.msg)."""
    NEW = 0
    VISIBLE = 1
    OCCLUDED = 2


@dataclass(frozen=True)
class TrackedPerson:
    """One track of a TrackArray, in its fixed frame (metres, m/s, seconds)."""
    track_id: int
    state: TrackState
    x: float
    y: float
    vx: float = 0.0
    vy: float = 0.0
    time_since_detection: float = 0.0

    def __post_init__(self):
        for name, limit in _LIMITS.items():
            value = getattr(self, name)
            if not math.isfinite(value):
                raise ValueError(f"track {self.track_id}: field {name} is not finite ({value})")
            if abs(value) > limit:
                raise ValueError(f"track {self.track_id}: field {name} = {value:g} is absurd (|{name}| > {limit:g})")
        if self.time_since_detection < 0.0:
            raise ValueError(f"track {self.track_id}: time_since_detection {self.time_since_detection:g} is negative")
        try:
            object.__setattr__(self, "state", TrackState(self.state))
        except ValueError:
            raise ValueError(f"track {self.track_id}: unknown state {self.state} (expected 0, 1 or 2)") from None


@dataclass(frozen=True)
class PersonInRobotFrame:
    """A track predicted to the control time, in base_link coordinates."""
    track_id: int
    state: TrackState
    x: float
    y: float
    vx: float
    vy: float
    time_since_detection: float

    @property
    def distance(self):
        return math.hypot(self.x, self.y)

    @property
    def bearing(self):
        """Angle from the robot's heading to the person, radians, positive to the left."""
        return math.atan2(self.y, self.x)


def predict_into_robot_frame(person, robot_pose, prediction_time):
    """`person` (fixed frame) moved along its velocity for `prediction_time` seconds, seen from `robot_pose`."""
    px = person.x + person.vx * prediction_time
    py = person.y + person.vy * prediction_time
    x, y = robot_pose.point_to_local(px, py)
    vx, vy = robot_pose.vector_to_local(person.vx, person.vy)
    return PersonInRobotFrame(person.track_id, person.state, x, y, vx, vy,
                              person.time_since_detection)


def people_from_track_array(message):
    """(people, problems) from an rgbd_people_tracking/TrackArray (any object with its fields).

    A track with a non-finite or absurd field (position, velocity, covariance, time since detection)
    or an unknown state is left out and described in `problems`, so one bad track does not stop the
    follower from reading the others.
    """
    people, problems = [], []
    for track in message.tracks:
        try:
            _check_covariance(track)
            people.append(TrackedPerson(
                track_id=int(track.id), state=track.state,
                x=float(track.position.x), y=float(track.position.y),
                vx=float(track.velocity.x), vy=float(track.velocity.y),
                time_since_detection=float(track.time_since_detection)))
        except ValueError as error:
            problems.append(f"TrackArray on frame '{message.header.frame_id}': {error}")
    return people, problems


def _check_covariance(track):
    for index, value in enumerate(getattr(track, "covariance", ())):
        if not (math.isfinite(value) and abs(value) <= MAX_ABS_COVARIANCE):
            raise ValueError(f"track {track.id}: covariance[{index}] = {value:g} is not finite or absurd "
                             f"(|c| > {MAX_ABS_COVARIANCE:g})")
