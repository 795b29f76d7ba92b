"""Which track the follower drives after.

Three modes, set at start-up and changeable at run time with `request`:
- a track id (>= 0): follow exactly that id;
- NEAREST_IN_FRONT (-1): wait for a visible person in front of the robot, lock on to the nearest
  one's id, then behave as if that id had been requested (the lock never moves to someone else);
- IDLE (any other negative value): follow nobody.
"""
import math

from .tracks import TrackState

NEAREST_IN_FRONT = -1


class TargetSelector:
    def __init__(self, params, requested_id=NEAREST_IN_FRONT):
        self._half_angle = math.radians(params.acquire_half_angle_deg)
        self._max_distance = params.acquire_max_distance
        self.request(requested_id)

    def request(self, requested_id):
        """Follow `requested_id` (see the module doc for -1 and other negative values)."""
        requested_id = int(requested_id)
        self.requested_id = requested_id
        self.target_id = requested_id if requested_id >= 0 else None
        # True once the target has appeared in a track message: its absence then means "deleted".
        self.target_seen = False

    @property
    def mode(self):
        if self.requested_id >= 0:
            return "id"
        if self.requested_id == NEAREST_IN_FRONT:
            return "nearest"
        return "idle"

    @property
    def locked_on(self):
        """True in nearest-in-front mode once a person has been chosen."""
        return self.requested_id == NEAREST_IN_FRONT and self.target_id is not None

    def is_candidate(self, person):
        """A person the nearest-in-front mode may lock on to (a PersonInRobotFrame)."""
        return (person.state == TrackState.VISIBLE and person.x > 0.0
                and abs(person.bearing) <= self._half_angle and person.distance <= self._max_distance)

    def update(self, people):
        """Chooses the target among `people` (PersonInRobotFrame, current control time).

        Returns the target's PersonInRobotFrame, or None when it is not among them (or there is no
        target yet). Ties on distance go to the lower id so the choice is repeatable.
        """
        if self.mode == "idle":
            return None
        if self.target_id is None:
            candidates = [p for p in people if self.is_candidate(p)]
            if not candidates:
                return None
            self.target_id = min(candidates, key=lambda p: (p.distance, p.track_id)).track_id
        for person in people:
            if person.track_id == self.target_id:
                self.target_seen = True
                return person
        return None
