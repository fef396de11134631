"""Unit conversions used by the models (SI inside; rpm only at the edges of a result)."""

import math

RAD_S_PER_RPM = math.pi / 30.0  # 1 rpm in rad/s.


def rpm_to_rad_s(speed_rpm):
    """Angular velocity [rad/s] of a speed [rpm] (floats or numpy arrays)."""
    return speed_rpm * RAD_S_PER_RPM


def rad_s_to_rpm(omega_rad_s):
    """Speed [rpm] of an angular velocity [rad/s] (floats or numpy arrays)."""
    return omega_rad_s / RAD_S_PER_RPM


def revolution_s(speed_rpm):
    """Duration of one revolution [s] at a speed [rpm]."""
    return 60.0 / speed_rpm


def hz_of_rpm(speed_rpm):
    """Revolutions per second [Hz] of a speed [rpm]."""
    return speed_rpm / 60.0
