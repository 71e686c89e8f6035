"""The flight software's input messages as their publishers would send them, for the
node-level tests of the estimator, the mode manager and the allocator."""
from cubesat_adcs.msg import (ActuationRecord, ActuatorCommand, AttitudeEstimate, FaultStatus,
                              StarTrackerMeasurement, TorqueCommand, WheelMeasurement)
from sensor_msgs.msg import Imu

import adcs_names as names
import node_harness as nh

IDENTITY = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]


def _header(m, clock, k, frame):
    m.header.stamp = clock.stamp(k)
    m.header.frame_id = frame
    return m


def gyro(clock, k, omega_B):
    m = _header(Imu(), clock, k, names.frame.BODY)
    m.orientation_covariance[0] = -1.0
    m.linear_acceleration_covariance[0] = -1.0
    nh.set_xyz(m.angular_velocity, omega_B)
    return m


def star_sample(clock, k, A_BN, v_N):
    """A valid, noise-free sample: s_B = A_BN v_N."""
    m = _header(StarTrackerMeasurement(), clock, k, names.frame.STAR_TRACKER)
    m.valid = True
    for i, v in enumerate(v_N):
        nh.set_xyz(m.v_N[i], nh.unit(v))
        nh.set_xyz(m.s_B[i], nh.mat_vec(A_BN, nh.unit(v)))
    return m


def wheels(clock, k, h_rw=None):
    m = _header(WheelMeasurement(), clock, k, names.frame.BODY)
    m.h_rw = list(h_rw) if h_rw is not None else [0.0] * nh.unit_counts()[1]
    return m


def command(clock, k, cls=ActuationRecord):
    """A tick without any actuation: the allocator's record (fsw/allocation, ActuationRecord)
    or, with cls=ActuatorCommand, the hardware command (actuators/command)."""
    m = _header(cls(), clock, k, names.frame.BODY)
    jets, wheels_ = nh.unit_counts()
    m.jet_on, m.h_dot_rw = [False] * jets, [0.0] * wheels_
    m.latch_valve_open = True
    return m


def estimate(clock, k, omega_B):
    """A valid estimate at the identity attitude (body = ECI) with the rate omega_B."""
    m = _header(AttitudeEstimate(), clock, k, names.frame.ECI)
    m.attitude_valid = True
    m.source = AttitudeEstimate.SOURCE_STAR_TRACKER
    m.A_BN = list(IDENTITY)
    m.orientation.w = 1.0
    nh.set_xyz(m.omega_BN_B, omega_B)
    nh.set_xyz(m.omega_gyro_B, omega_B)
    m.time_since_fix = 0.0
    return m


def faults(clock, k):
    """No fault detected, nothing pending."""
    m = _header(FaultStatus(), clock, k, names.frame.BODY)
    jets, wheels_ = nh.unit_counts()
    m.jet_stuck_open, m.jet_stuck_closed, m.wheel_failed = [False] * jets, [False] * jets, [
        False] * wheels_
    return m


def torque_command(clock, k, torque_B, mode, actuators=TorqueCommand.ACTUATORS_WHEELS_AND_JETS):
    m = _header(TorqueCommand(), clock, k, names.frame.BODY)
    m.mode = mode
    nh.set_xyz(m.torque_B, torque_B)
    m.actuators = actuators
    m.target = TorqueCommand.TARGET_SUN
    m.A_TN = list(IDENTITY)
    m.error_angle = 0.01
    m.sunlit = True
    return m


def restamp(m, clock, k):
    """m stamped for tick k (stale: one already accepted; or far in the future)."""
    m.header.stamp = clock.stamp(k)
    return m


def off_grid(m, clock, k):
    m.header.stamp = clock.stamp(k, clock.dt_ns // 3)
    return m
