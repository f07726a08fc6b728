"""Coefficient conventions and efficiencies (docs/method.md sections 2 and 5).

Rotorcraft convention, on the disk area A = pi R^2 and tip speed Omega R:
    CT = T / (rho A (Omega R)^2),  CQ = Q / (rho A R (Omega R)^2),  CP = P / (rho A (Omega R)^3) = CQ
Propeller convention, on the revolutions per second n and diameter D:
    CT_prop = T / (rho n^2 D^4),   CP_prop = P / (rho n^3 D^5),      J = V / (n D)
The two are never mixed: CT_prop = CT pi^3 / 4, CP_prop = CP pi^4 / 4.
"""
from __future__ import annotations

import math

import numpy as np

from coaxprop.core import dual


def rotorcraft_coefficients(thrust, torque, power, density, radius, omega):
    """(CT, CQ, CP) on rho pi R^2 (Omega R)^2 [* R, * Omega R]."""
    q = density * math.pi * radius**2 * (omega * radius) ** 2
    return thrust / q, torque / (q * radius), power / (q * omega * radius)


def propeller_coefficients(thrust, power, speed, density, radius, omega):
    """(CT_prop, CP_prop, J) on rho n^2 D^4, rho n^3 D^5 and n D, with n = Omega / 2 pi [1/s]."""
    n = omega / (2.0 * math.pi)
    d = 2.0 * radius
    return thrust / (density * n**2 * d**4), power / (density * n**3 * d**5), speed / (n * d)


def airspeed(freestream):
    """|V| [m/s] of freestream velocities (last axis: the three components, any frame), as
    sqrt(vx^2 + vy^2 + vz^2) elementwise, so that one point's speed is the same bits alone or in
    a batch."""
    v = np.asarray(freestream, dtype=float)
    if v.ndim == 1:  # one point: the same operations on Python floats (the same bits, a tenth of the cost)
        vx, vy, vz = v.tolist()
        return math.sqrt(vx * vx + vy * vy + vz * vz)
    vx, vy, vz = v[..., 0], v[..., 1], v[..., 2]
    return np.sqrt(vx * vx + vy * vy + vz * vz)


def propulsive_efficiency(thrust, power, axial_speed):
    """eta = T V / P, V the axial component of the oncoming flow [m/s]; None unless the rotor
    absorbs power while moving forward along its axis (V > 0, P > 0)."""
    if axial_speed > 0.0 and power > 0.0:
        return thrust * axial_speed / power
    return None


def figure_of_merit(CT, CP):
    """Hover figure of merit FM = CT^1.5 / (sqrt(2) CP); None unless CT > 0 and CP > 0."""
    if CT > 0.0 and CP > 0.0:
        return CT**1.5 / (math.sqrt(2.0) * CP)
    return None


def ideal_induced_power_coefficient(CT, climb_ratio=0.0):
    """Ideal (actuator-disk) induced power, CP_ideal = CT (sqrt(lambda^2 + 2 CT) - lambda) / 2,
    lambda = V / (Omega R) the climb inflow ratio (Leishman & Ananthan 2008; docs/method.md eq. 36)."""
    return CT * (dual.sqrt(climb_ratio**2 + 2.0 * abs(CT)) - climb_ratio) / 2.0
