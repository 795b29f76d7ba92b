"""The simulated differential-drive base (no ROS)."""
import math

import pytest

from rgbd_people_tracking_tooling.simulation.diff_drive import DiffDriveParams, DiffDriveSimulator, integrate_arc
from rgbd_people_tracking.follower.geometry import Pose2D, wrap_angle


def drive(simulator, linear, angular, duration, period=0.05):
    """Sends the same command every `period` seconds for `duration` seconds, like a 20 Hz follower."""
    t = simulator.time
    end = t + duration
    while t < end - 1e-9:
        simulator.set_command(linear, angular, t)
        t = min(t + period, end)
        simulator.advance(t)
    return simulator.pose


def test_straight_line_along_the_heading():
    simulator = DiffDriveSimulator(DiffDriveParams(initial_x=1.0, initial_y=2.0, initial_yaw=math.radians(30)))
    pose = drive(simulator, 0.8, 0.0, 5.0)
    assert pose.x == pytest.approx(1.0 + 4.0 * math.cos(math.radians(30)))
    assert pose.y == pytest.approx(2.0 + 4.0 * math.sin(math.radians(30)))
    assert pose.yaw == pytest.approx(math.radians(30))


def test_constant_turn_draws_a_circle_of_radius_v_over_w():
    simulator = DiffDriveSimulator()
    v, w = 0.6, 0.4  # radius 1.5 m, centre (0, 1.5) for a robot starting at the origin facing +x
    full_turn = 2 * math.pi / w
    samples = []
    t = 0.0
    while t < full_turn:
        simulator.set_command(v, w, t)
        t = min(t + 0.05, full_turn)
        samples.append(simulator.advance(t))
    for pose in samples:
        assert math.hypot(pose.x, pose.y - 1.5) == pytest.approx(1.5, abs=1e-9)
        # Heading tangent to the circle.
        assert wrap_angle(pose.yaw - math.atan2(pose.y - 1.5, pose.x) - math.pi / 2) == pytest.approx(0.0, abs=1e-9)
    # A full turn brings it back to the start.
    end = samples[-1]
    assert (end.x, end.y, end.yaw) == pytest.approx((0.0, 0.0, 0.0), abs=1e-9)


def test_turning_in_place():
    pose = integrate_arc(Pose2D(1.0, 1.0, 0.0), 0.0, 1.0, math.pi / 2)
    assert (pose.x, pose.y, pose.yaw) == pytest.approx((1.0, 1.0, math.pi / 2))


def test_stops_when_commands_time_out():
    simulator = DiffDriveSimulator(DiffDriveParams(cmd_timeout=0.5))
    simulator.set_command(1.0, 0.0, 0.0)
    pose = simulator.advance(3.0)
    assert pose.x == pytest.approx(0.5)  # drove for exactly cmd_timeout
    assert simulator.linear == 0.0
    assert not simulator.command_active(3.0)


def test_speed_and_acceleration_limits_of_the_base():
    params = DiffDriveParams(max_linear_speed=0.5, max_linear_accel=1.0, max_angular_speed=1.0)
    simulator = DiffDriveSimulator(params)
    simulator.set_command(2.0, 3.0, 0.0)
    simulator.advance(0.25)
    assert simulator.linear == pytest.approx(0.25)    # ramping at 1 m/s^2
    assert simulator.angular == pytest.approx(1.0)    # saturated, no angular ramp configured
    drive(simulator, 2.0, 0.0, 1.0)
    assert simulator.linear == pytest.approx(0.5)


def test_ramped_start_covers_half_a_t_squared():
    simulator = DiffDriveSimulator(DiffDriveParams(max_linear_accel=1.0))
    drive(simulator, 1.0, 0.0, 1.0)
    assert simulator.pose.x == pytest.approx(0.5, abs=1e-9)


def test_non_finite_command_is_rejected():
    simulator = DiffDriveSimulator()
    with pytest.raises(ValueError, match="not finite"):
        simulator.set_command(float("nan"), 0.0, 0.0)


def test_reset_puts_the_robot_back():
    simulator = DiffDriveSimulator(DiffDriveParams(initial_x=2.0))
    drive(simulator, 1.0, 0.5, 2.0)
    simulator.reset(simulator.params.initial_pose, 0.0)
    assert simulator.pose == Pose2D(2.0, 0.0, 0.0) and simulator.linear == 0.0
    assert not simulator.command_active(0.0)


@pytest.mark.parametrize("field, value", [("cmd_timeout", 0.0), ("max_linear_speed", -1.0),
                                          ("rate", float("nan")), ("initial_yaw", float("inf"))])
def test_bad_parameters_name_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        DiffDriveParams(**{field: value})


def test_same_odom_and_base_frame_is_rejected():
    with pytest.raises(ValueError, match="odom_frame"):
        DiffDriveParams(odom_frame="base_link")
