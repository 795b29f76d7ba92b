"""Why the follower is not driving after its target, and the checks that decide it."""
import enum
import math


class StopReason(str, enum.Enum):
    """The follower's state: FOLLOWING, or the reason it stopped (the value is what ~status shows)."""
    FOLLOWING = "following"
    IDLE = "idle"                                          # asked to follow nobody
    NO_TARGET = "no_target"                                # nearest-in-front mode, nobody in front yet
    TARGET_NOT_SEEN = "target_not_seen"                    # requested id not (yet) among the tracks
    TARGET_NOT_CONFIRMED = "target_not_confirmed"          # the target's track is still NEW
    TARGET_LOST = "target_lost"                            # the target's track was deleted by the tracker
    TARGET_OCCLUDED_TOO_LONG = "target_occluded_too_long"  # undetected longer than occlusion_timeout
    TARGET_VANISHED = "target_vanished"                    # undetected, and nothing explains it
    TARGET_TOO_CLOSE = "target_too_close"                  # closer than min_distance: no forward motion
    PERSON_IN_PATH = "person_in_path"                      # someone else closer than min_distance ahead
    TRACKS_STALE = "tracks_stale"                          # no recent track message
    CLOCK_JUMP = "clock_jump"                              # time jumped; waiting for fresh tracks
    ROBOT_POSE_UNAVAILABLE = "robot_pose_unavailable"      # no recent fixed frame -> base_link transform

    def __str__(self):
        return self.value


# Reasons under which the control law still runs, with forward motion held at zero.
STEERING_ALLOWED = (StopReason.FOLLOWING, StopReason.TARGET_TOO_CLOSE, StopReason.PERSON_IN_PATH)


def explain_missed_detections(target, others, params):
    """Why the target may be undetected though still there, or None if nothing explains it.

    target and others are PersonInRobotFrame at the control time. Explanations: the target is
    predicted outside the camera's horizontal field of view (turning brings it back), or another
    person is between the robot and the target, within occluder_clearance of the line of sight.
    """
    if abs(target.bearing) > math.radians(params.camera_half_fov_deg):
        return "predicted outside the camera's view"
    d = target.distance
    if d <= 0.0:
        return None
    ux, uy = target.x / d, target.y / d
    for other in others:
        along = other.x * ux + other.y * uy
        across = abs(-other.x * uy + other.y * ux)
        if 0.0 < along < d and across <= params.occluder_clearance:
            return f"behind track {other.track_id}"
    return None


def people_in_path(others, params):
    """The people (PersonInRobotFrame) ahead of the robot within path_half_width of its centre line."""
    return [p for p in others if p.x > 0.0 and abs(p.y) <= params.path_half_width]
