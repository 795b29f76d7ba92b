"""The follower's control law: target position in base_link -> (linear, angular) velocity.

With the target at distance d and bearing b (positive to the left), moving with radial velocity
v_r and tangential velocity v_t relative to the floor, the robot's motion (v forward, w turning)
changes them as
    d' = v_r - v cos(b)          b' = v_t / d + v sin(b) / d - w.
Asking for d' = -k_d (d - d_set) and b' = -k_b b gives
    v = (f v_r + k_d (d - d_set)) cos(b)       w = k_b b + (f v_t + v sin(b)) / d
where f (velocity_feedforward) scales the target's own motion: without it a walking person is
followed at d_set + v_person / k_d. cos(b) (not 1/cos(b)) makes the robot turn first and drive
after when the person is far to the side. Limits come after the law: a braking envelope so the robot
can always stop before min_distance, speed limits, then acceleration limits.
"""
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class VelocityCommand:
    linear: float = 0.0    # m/s along base_link x
    angular: float = 0.0   # rad/s about base_link z


def ramp_toward(current, desired, dt, max_accel, max_decel):
    """`current` moved toward `desired` in `dt` seconds with bounded acceleration.

    Growing in magnitude (same sign) is bounded by max_accel, shrinking toward zero by max_decel;
    a change of sign first brakes to zero, then accelerates with whatever time is left.
    """
    if dt <= 0.0:
        return current
    same_direction = current == 0.0 or (current > 0.0) == (desired > 0.0) or desired == 0.0
    if same_direction:
        if abs(desired) >= abs(current):
            step = max_accel * dt
        else:
            step = max_decel * dt
        return current + max(-step, min(step, desired - current))
    time_to_stop = abs(current) / max_decel
    if time_to_stop >= dt:
        return current - math.copysign(max_decel * dt, current)
    step = max_accel * (dt - time_to_stop)
    return max(-step, min(step, desired))


def braking_speed_limit(gap, max_decel):
    """Highest forward speed from which the robot stops within `gap` metres (0 when gap <= 0)."""
    return math.sqrt(2.0 * max_decel * gap) if gap > 0.0 else 0.0


def desired_velocity(target, params):
    """Velocity the law asks for (before any limit), for `target` a PersonInRobotFrame."""
    d = max(target.distance, 1e-6)
    b = target.bearing
    ux, uy = target.x / d, target.y / d
    radial_velocity = target.vx * ux + target.vy * uy
    tangential_velocity = -target.vx * uy + target.vy * ux
    f = params.velocity_feedforward
    linear = (f * radial_velocity + params.distance_gain * (d - params.follow_distance)) * max(0.0, math.cos(b))
    # Near the robot 1/d grows fast; min_distance bounds it.
    d_for_rates = max(d, params.min_distance)
    angular = params.bearing_gain * b + (f * tangential_velocity + linear * math.sin(b)) / d_for_rates
    return VelocityCommand(linear, angular)


def limit_velocity(desired, params, forward_gap):
    """`desired` clipped to the speed limits and to the braking envelope for `forward_gap` metres.

    forward_gap is how far the robot may still drive before it is min_distance from the target or
    from a person in its path.
    """
    linear = min(desired.linear, params.max_linear_speed,
                 braking_speed_limit(forward_gap, params.max_linear_decel))
    reverse_limit = params.max_reverse_speed if params.allow_reverse else 0.0
    linear = max(linear, -reverse_limit)
    angular = max(-params.max_angular_speed, min(params.max_angular_speed, desired.angular))
    return VelocityCommand(linear, angular)


class AccelerationLimiter:
    """Keeps the last command and lets the next one differ only as the acceleration limits allow."""

    def __init__(self, params):
        self._params = params
        self.last = VelocityCommand()

    def reset(self):
        self.last = VelocityCommand()

    def apply(self, desired, dt):
        p = self._params
        linear = ramp_toward(self.last.linear, desired.linear, dt, p.max_linear_accel, p.max_linear_decel)
        angular = ramp_toward(self.last.angular, desired.angular, dt, p.max_angular_accel, p.max_angular_accel)
        self.last = VelocityCommand(linear, angular)
        return self.last
