"""Every parameter of the person follower, with its default, read from one mapping.

The node passes its private parameters (`rospy.get_param('~')`) to `FollowerParams.from_mapping`;
config/follower.yaml documents the same keys with the same defaults (a unit test keeps them equal).
"""
import dataclasses
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class FollowerParams:
    # Node
    rate: float = 20.0                     # Hz: cmd_vel and ~status are published at this rate
    base_frame: str = "base_link"          # robot frame the control law works in
    initial_target_id: int = -1            # >= 0: follow that track id; -1: nearest person in front; < -1: idle
    log_throttle_period: float = 2.0       # s between repeated log lines about the same stop reason

    # Control law
    follow_distance: float = 1.0           # m kept between the robot and the target
    min_distance: float = 0.5              # m: never drive forward when the target (or a person in the path) is closer
    distance_gain: float = 1.0             # 1/s: linear velocity per metre of distance error
    bearing_gain: float = 2.0              # 1/s: angular velocity per radian of bearing error
    velocity_feedforward: float = 1.0      # 0..1: share of the target's own motion added to the command
    max_linear_speed: float = 1.5          # m/s forward
    allow_reverse: bool = False            # back away from a target closer than follow_distance
    max_reverse_speed: float = 0.3         # m/s backwards, when allow_reverse
    max_linear_accel: float = 1.5          # m/s^2 when speeding up
    max_linear_decel: float = 4.0          # m/s^2 when slowing down or stopping
    max_angular_speed: float = 1.5         # rad/s
    max_angular_accel: float = 4.0         # rad/s^2 (speeding up and slowing down)
    max_prediction_time: float = 0.5       # s: tracks are extrapolated to the control time, at most this far

    # Target selection ("nearest person in front")
    acquire_half_angle_deg: float = 30.0   # deg either side of the heading a person must be in
    acquire_max_distance: float = 3.5      # m

    # Safety
    stale_timeout: float = 0.5             # s: stop when the newest track message is older than this
    occlusion_timeout: float = 2.0         # s: stop when the target has not been detected for this long
    vanish_timeout: float = 0.25           # s: stop sooner when nothing explains the missing detections
    occluder_clearance: float = 0.6        # m: a closer person this near the line of sight explains an occlusion
    camera_half_fov_deg: float = 28.5      # deg: a target predicted outside the view explains missed detections
    path_half_width: float = 0.4           # m: other people within this of the robot's centre line block it
    stop_for_people_in_path: bool = True
    clock_jump_threshold: float = 1.0      # s: a forward clock step larger than this is a jump (backwards: any)
    robot_pose_timeout: float = 0.5        # s: stop when the newest odom -> base_link transform is older

    def __post_init__(self):
        positive = ("rate", "follow_distance", "min_distance", "distance_gain", "bearing_gain",
                    "max_linear_speed", "max_linear_accel", "max_linear_decel", "max_angular_speed",
                    "max_angular_accel", "acquire_half_angle_deg", "acquire_max_distance",
                    "stale_timeout", "occlusion_timeout", "vanish_timeout", "camera_half_fov_deg",
                    "clock_jump_threshold", "robot_pose_timeout", "log_throttle_period")
        non_negative = ("max_reverse_speed", "max_prediction_time", "occluder_clearance",
                        "path_half_width", "velocity_feedforward")
        for name in positive:
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"follower parameter '{name}' must be a positive number, got {value!r}")
        for name in non_negative:
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"follower parameter '{name}' must be >= 0, got {value!r}")
        if self.min_distance >= self.follow_distance:
            raise ValueError(f"follower parameter 'min_distance' ({self.min_distance}) must be smaller than "
                             f"'follow_distance' ({self.follow_distance})")
        if self.vanish_timeout > self.occlusion_timeout:
            raise ValueError(f"follower parameter 'vanish_timeout' ({self.vanish_timeout}) must not exceed "
                             f"'occlusion_timeout' ({self.occlusion_timeout})")
        if not self.base_frame:
            raise ValueError("follower parameter 'base_frame' must not be empty")

    @classmethod
    def from_mapping(cls, mapping, source="parameters"):
        """(params, unknown_keys) from a dict such as the node's private parameters; see params_from_mapping."""
        return params_from_mapping(cls, mapping, source)


def params_from_mapping(cls, mapping, source="parameters"):
    """An instance of the parameter dataclass `cls` from a dict.

    Returns (params, unknown_keys). A value of the wrong type or out of range raises ValueError
    naming the key and `source`; unknown keys are returned so the caller can warn about typos.
    Integers are accepted for float parameters (YAML writes 1.0 as 1 easily).
    """
    fields = {f.name: f for f in dataclasses.fields(cls)}
    values, unknown = {}, []
    for key, value in dict(mapping).items():
        if key not in fields:
            unknown.append(key)
            continue
        values[key] = _coerce(key, value, type(fields[key].default), source)
    try:
        return cls(**values), sorted(unknown)
    except ValueError as error:
        raise ValueError(f"{source}: {error}") from None


def _coerce(key, value, expected, source):
    if expected is bool:
        if isinstance(value, bool):
            return value
    elif expected is int:
        if isinstance(value, int) and not isinstance(value, bool):
            return value
    elif expected is float:
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return float(value)
    elif expected is str:
        if isinstance(value, str):
            return value
    raise ValueError(f"{source}: parameter '{key}' must be {expected.__name__}, got {value!r}")
