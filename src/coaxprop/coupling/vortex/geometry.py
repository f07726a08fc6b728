"""Landgrebe's prescribed hover wake for every trailed vortex of a blade (Landgrebe 1972).

Tip vortex, released at the blade tip, at wake age zeta [rad] (coupling/coaxial/wake.py):

    r / R = A + (1 - A) exp(-(0.145 + 27 CT) zeta),   A = 0.78
    z / R = s1 zeta  (zeta <= 2 pi / Nb),   s1 2 pi / Nb + s2 (zeta - 2 pi / Nb)  beyond,
    s1 = 0.25 (CT / sigma + 0.001 theta_tw) + lambda,   s2 = (1.41 + 0.0141 theta_tw) sqrt(CT / 2) + lambda

Inboard vortex sheet (Landgrebe's, as Leishman's Principles of Helicopter Aerodynamics gives it),
linear in the radius of release r_0:

    z / R = (r_0 / R) 2.2 sqrt(CT / 2) zeta  (zeta <= 2 pi / Nb),
            (r_0 / R) (2.2 sqrt(CT / 2) 2 pi / Nb + 2.7 sqrt(CT / 2) (zeta - 2 pi / Nb))  beyond,
    plus lambda zeta.

z downstream; lambda is Landgrebe's convection term: the climb ratio U_z / (Omega R) plus, in a
coaxial pair, the other rotor's mean induced axial velocity at this rotor's disk over Omega R (a
uniform convection, docs/vortex-wake.md). A trailer descends at the blend w (tip vortex) + (1 - w)
(sheet) of the two rates, w its share of the tip vortex (tip_shares: 0 inboard of the circulation's
outermost peak, rising to 1 at the centroid of the vorticity outboard of it, where Betz's roll-up
puts the tip vortex; a continuous function of the circulation), each contracting from its own radius,
r = r_0 (r_tip / R) (an assumption: Landgrebe gives the sheet's descent, not its contraction).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from coaxprop.coupling.coaxial.wake import LANDGREBE_A

SHEET_K1, SHEET_K2 = 2.2, 2.7  # inboard sheet descent, times sqrt(CT / 2) (Landgrebe)


@dataclass(frozen=True)
class WakeShape:
    """What the prescribed wake depends on: the rotor's CT (own disk and tip speed), thrust-weighted
    solidity sigma, linear twist theta_tw [deg per R], blade count, the convection ratio lambda
    (climb plus the other rotor's induction, over Omega R) and the radius of the bound
    circulation's peak r_peak [m] (where the tip vortex's vorticity starts); tip_share: each trailer's
    share of the tip vortex's path (tip_shares), () for the switch at r_peak (outboard: the tip's)."""

    CT: float
    sigma: float
    twist_deg_per_R: float
    blades: int
    convection: float
    r_peak: float
    far_rates: tuple = ()  # each trailer's descent per radian over R beyond the first blade passage, () for Landgrebe's
    tip_share: tuple = ()  # each trailer's weight of the tip vortex's path against the sheet's
    inplane: float = 0.0  # the in-plane freestream over Omega R, mu (oblique flow)
    free_axial: float = 0.0  # the axial freestream over Omega R, lambda_c (climb; the contraction's scale)


def force_free_far_rates(strength, blades: int, omega: float, radius: float, convection: float,
                         inplane: float = 0.0) -> np.ndarray:
    """Descent per radian of wake age over R of every trailer in the far wake, where each trailer moves
    with the mean of the axial velocities just inside and outside it (the force-free far wake of
    stacked vortex cylinders, Betz's condition for a wake that carries no load).

    A helix of circulation sigma_k and pitch P_k = 2 pi rate_k R per blade, B blades, is a cylinder of
    axial velocity jump g_k = B sigma_k / P_k; inside all cylinders outboard of trailer k the velocity is
    U_k = sum_(j outboard) g_j, so, over Omega R, with c_k = B sigma_k / (Omega R^2) and lambda the
    convection ratio,

        rate_k = lambda + U_k + c_k / (4 pi rate_k),  i.e.  rate_k = (b + sqrt(b^2 + c_k / pi)) / 2,  b = lambda + U_k,

    solved from the tip inward (U_tip = 0). For one trailer of a uniformly loaded rotor in hover,
    c = 2 pi CT and rate = sqrt(CT / 2): the momentum-theory induced velocity, the far wake velocity
    inside twice that. strength (n_t,) [m^2/s] ordered root to tip (trailer b carries
    Gamma_b-1 - Gamma_b, the tip's the tip panel's circulation).

    In oblique flow (inplane = mu, the in-plane freestream over Omega R) the wake is a skewed cylinder
    whose turns lie 2 pi R sqrt(rate^2 + mu^2) apart along its axis, so its jump (along the rotor axis)
    is c_k / (2 pi sqrt(rate_k^2 + mu^2)) (Coleman, Feingold & Stempin 1945: the jump of a skewed
    cylinder of tangential vorticity) and rate_k = b + c_k / (4 pi sqrt(rate_k^2 + mu^2)), solved by
    Newton's method (the left side minus the right rises with rate_k); the same as above at mu = 0.
    """
    c = blades * np.asarray(strength, dtype=float) / (omega * radius**2)
    rate = np.zeros(c.size)
    inside = 0.0
    floor = 1e-3 + max(convection, 0.0)
    mu2 = inplane * inplane
    for k in range(c.size - 1, -1, -1):
        b = convection + inside
        x = max(0.5 * (b + math.sqrt(max(b * b + c[k] / math.pi, 0.0))), floor)
        if mu2 > 0.0:
            for _ in range(30):
                q = math.sqrt(x * x + mu2)
                f = x - b - c[k] / (4.0 * math.pi * q)
                x_new = max(x - f / (1.0 + c[k] * x / (4.0 * math.pi * q**3)), 0.5 * x, floor)
                if abs(x_new - x) <= 1e-14 * x:
                    break
                x = x_new
        rate[k] = x
        inside += c[k] / (2.0 * math.pi * math.sqrt(x * x + mu2))
    return rate


def tip_shares(edges, r, gamma) -> np.ndarray:
    """Each trailer's share w of the tip vortex's path (the rest the sheet's), a continuous function of
    the circulation (so the wake does not jump when the peak moves a panel).

    The tip vortex rolls up from the vorticity outboard of the circulation's outermost peak (r_p,
    Gamma_p: the vertex of the parabola through the peak panel and its neighbours) and sits at its
    centroid (Betz), r_v = r_p + (1 / Gamma_p) int_(r_p)^R Gamma dr; a trailer at r_0 follows

        w = clip((r_0 - r_p) / (r_v - r_p), 0, 1)

    of the tip vortex's path: the sheet's inboard of the peak, the tip vortex's beyond the centroid.
    edges (n + 1,) [m] the panel edges, r (n,) [m] the control radii, gamma (n,) the panels' circulation.
    """
    edges, r, g = (np.asarray(x, dtype=float) for x in (edges, r, gamma))
    if not np.any(g > 0.0):
        return np.ones(edges.size)
    r_p, g_p = peak_vertex(r, g)
    outboard = np.maximum(edges[1:] - np.maximum(edges[:-1], r_p), 0.0)
    r_v = r_p + float(np.sum(g * outboard)) / g_p
    width = max(r_v - r_p, 1e-6 * edges[-1])
    return np.clip((edges - r_p) / width, 0.0, 1.0)


def peak_vertex(r, gamma, end: int | None = None) -> tuple[float, float]:
    """Radius [m] and value of the circulation's outer peak, a continuous function of the circulation.

    The outermost maximum k_1 (scanning in from the tip, or from index `end`, while the circulation
    rises), refined to the vertex (r_1, Gamma_1) of the parabola through it and its neighbours: where
    two neighbours are equal both parabolas put it midway between them, so it moves continuously from
    panel to panel. Where the circulation inboard of it rises above Gamma(k_1) again (a plateau with a
    shallow dip, as on a twisted propeller whose root is stalled), that outermost maximum stops being
    one the moment its dip fills in, and the peak would jump inward to the next; instead the peak is
    moved towards the inboard peak (r_i, Gamma_i, this rule applied inboard of the dip) by

        s = (Gamma_i - Gamma(k_1)) / (Gamma_i - Gamma_d),   r_p = r_1 + s (r_i - r_1),
        Gamma_p = Gamma_1 + s (Gamma_i - Gamma_1),

    Gamma_d the dip's least circulation: s = 0 where the inboard circulation does not exceed the outer
    maximum (the outer peak alone, as before), s -> 1 as the dip fills in (Gamma_d -> Gamma(k_1)),
    where the scan would pass it. Without it the wake's shape jumped between two states and its
    iteration alternated between them (docs/vortex-wake.md, "The stalled root in hover")."""
    g = np.asarray(gamma, dtype=float)
    k = g.size - 1 if end is None else end
    while k > 0 and g[k - 1] >= g[k]:
        k -= 1
    if k == 0 or k == g.size - 1:
        r_1, g_1 = float(r[k]), float(g[k])
    else:
        x, y = r[k - 1:k + 2], g[k - 1:k + 2]
        a, b, c = np.polyfit(x - x[1], y, 2)
        if a >= 0.0:
            r_1, g_1 = float(r[k]), float(g[k])
        else:
            dx = float(np.clip(-b / (2.0 * a), x[0] - x[1], x[2] - x[1]))
            r_1, g_1 = float(x[1] + dx), float(c + b * dx + a * dx * dx)
    if k == 0 or float(np.max(g[:k])) <= g[k]:
        return r_1, g_1
    d = k - 1  # the dip: scanning in from k while the circulation falls
    while d > 0 and g[d - 1] <= g[d]:
        d -= 1
    r_i, g_i = peak_vertex(r, g, d)
    s = float(np.clip((g_i - g[k]) / (g_i - g[d]), 0.0, 1.0)) if g_i > g[k] else 0.0
    return r_1 + s * (r_i - r_1), g_1 + s * (g_i - g_1)


def tip_descent_rates(shape: WakeShape) -> tuple[float, float]:
    """s1, s2: the tip vortex's descent per radian of wake age over R, before and after the next blade."""
    CT = max(shape.CT, 0.0)
    s1 = 0.25 * (CT / shape.sigma + 0.001 * shape.twist_deg_per_R) + shape.convection
    s2 = (1.41 + 0.0141 * shape.twist_deg_per_R) * math.sqrt(CT / 2.0) + shape.convection
    return s1, s2


def tip_contraction(CT: float, age, scale: float = 1.0) -> np.ndarray:
    """r_tip / R at wake age [rad] (Landgrebe), the contraction 1 - A times scale (contraction_scale)."""
    amplitude = (1.0 - LANDGREBE_A) * scale
    return 1.0 - amplitude + amplitude * np.exp(-(0.145 + 27.0 * max(CT, 0.0)) * np.asarray(age, float))


def contraction_scale(CT: float, free_axial: float, inplane: float) -> float:
    """Landgrebe's hover contraction scaled to a freestream by momentum theory's: the far wake's
    radius over R is sqrt(|V + v| / |V + 2 v|) (V = (mu, lambda_c) the freestream, v = lambda_i along the
    axis, Glauert's lambda_i = CT / (2 sqrt(mu^2 + (lambda_c + lambda_i)^2))), 1 / sqrt 2 in hover, so

        scale = (1 - sqrt(|V + v| / |V + 2 v|)) / (1 - 1 / sqrt 2),

    1 in hover, falling to 0 as the freestream outgrows the induced velocity (a propeller in cruise)."""
    CT, mu, lc = max(CT, 0.0), abs(inplane), max(free_axial, 0.0)
    if mu == 0.0 and lc == 0.0:
        return 1.0
    li = math.sqrt(CT / 2.0)
    for _ in range(60):
        li_new = CT / (2.0 * math.sqrt(mu * mu + (lc + li) ** 2))
        if abs(li_new - li) <= 1e-14:
            break
        li = 0.5 * (li + li_new)
    ratio = math.sqrt(math.hypot(mu, lc + li) / math.hypot(mu, lc + 2.0 * li)) if li > 0.0 else 1.0
    return (1.0 - ratio) / (1.0 - math.sqrt(0.5))


def trailer_paths(release_r, radius: float, shape: WakeShape, age):
    """Radii [m] and descents [m] of trailers released at radii release_r [m] (n_t,) at wake ages
    age [rad] (n_a,), each (n_t, n_a), and each trailer's descent per radian at the last age [m/rad]."""
    r0 = np.asarray(release_r, dtype=float)[:, None]
    age = np.asarray(age, dtype=float)[None, :]
    psi_b = 2.0 * math.pi / shape.blades
    s1, s2_landgrebe = tip_descent_rates(shape)
    s2: float | np.ndarray = s2_landgrebe
    root = math.sqrt(max(shape.CT, 0.0) / 2.0)
    q1, q2 = (r0 / radius) * SHEET_K1 * root + shape.convection, (r0 / radius) * SHEET_K2 * root + shape.convection
    w = (np.asarray(shape.tip_share, dtype=float)[:, None] if len(shape.tip_share)
         else (r0 > shape.r_peak).astype(float))
    if len(shape.far_rates):
        q2 = s2 = np.asarray(shape.far_rates, dtype=float)[:, None]
    first = np.minimum(age, psi_b)
    later = np.maximum(age - psi_b, 0.0)
    first_rate = (w * s1 + (1.0 - w) * q1) * np.ones_like(r0)
    later_rate = (w * s2 + (1.0 - w) * q2) * np.ones_like(r0)
    z = (first_rate * first + later_rate * later) * radius
    r = r0 * tip_contraction(shape.CT, age, contraction_scale(shape.CT, shape.free_axial, shape.inplane))
    rate = (later_rate if age[0, -1] > psi_b else first_rate)[:, 0] * radius
    return r, z, rate


def crossing(shape: WakeShape, radius: float, distance: float) -> tuple[float, float]:
    """Where the tip vortex crosses a plane `distance` [m] downstream: (r / R, wake age [rad]);
    (nan, inf) if it never gets there."""
    s1, s2 = tip_descent_rates(shape)
    h = distance / radius
    psi_b = 2.0 * math.pi / shape.blades
    if s1 > 0.0 and s1 * psi_b >= h:
        age = h / s1
    elif s2 > 0.0:
        age = psi_b + (h - s1 * psi_b) / s2
    else:
        return math.nan, math.inf
    return float(tip_contraction(shape.CT, age, contraction_scale(shape.CT, shape.free_axial, shape.inplane))), age
