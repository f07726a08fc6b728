"""Blade element momentum theory with swirl: the section residual, its bracketed root, the loads.

The induced velocity w is normal to the resultant velocity W at the blade (Betz; docs/method.md
section 2). With the arriving axial velocity U_z and tangential speed U_t = Omega r + U_theta,

    W = U_z sin(phi) + U_t cos(phi),      w = U_t sin(phi) - U_z cos(phi),     w_a = w cos(phi)

and momentum on the annulus equals the blade-element circulation. Written as one residual in the
inflow angle phi (Thiele, Obster & Hornung's eq. 14 divided by W, so the trivial root W = 0 is gone):

    f(phi) = 4 pi r F q w - (B c cl / 2) W,     q = |U_z + w_a| / W = |sin(phi)|

q is the momentum theory's mass-flux speed |U_z + w_a| over W. With an in-plane freestream speed
U_p (edgewise or oblique flight) the mass flux through the annulus is that of the resultant speed
at the disk, as in Glauert's momentum theory of a rotor in forward flight (Glauert 1926, ARC R&M
1111; Johnson, Helicopter Theory, sec. 4.1: T = 2 rho A v sqrt(V_p^2 + (V_z + v)^2)):

    q = sqrt((U_z + w_a)^2 + U_p^2) / W,

so the induced velocity falls with forward speed (translational lift, the power bucket) and the
momentum balance has a root in every state where U_p > 0. In axial flow U_p = 0 and q is as
above. U_p is the uniform freestream's in-plane speed at the hub (not the rotation, nor another
rotor's swirl or a vortex's, which carry no mass through the disk); Rotor.momentum = "axial"
leaves it out (docs/method.md section 2 as written, Thiele, Obster & Hornung's equations). Momentum theory fails in the
turbulent-wake and vortex-ring states, where the rotor opposes the flow through it and
a = -w_a / U_z > 0.4 (a windmilling propeller; a rotor in axial descent). There the mass-flux speed
is taken from Buhl's empirical curve (NREL/TP-500-36834, 2005; F = 1 inside it, F multiplies the
momentum term as elsewhere) for 0.4 < a < 1, and from a cubic joining Buhl's value and slope at
a = 1 to the hover point (U_z = 0, q = |sin phi|) for a > 1 (U_p added in quadrature as above).
Written with s = U_z / w_a in (-2.5, 0):

    |U_z + w_a| -> |w_a| g(s),  g = 2/9 s^2 + 1/9 s + 7/18  (s <= -1),
                                g = 1/2 - t/3 + 7/6 t^2 - t^3/3, t = s + 1  (s > -1)

g joins the momentum value |1 + s| with a continuous slope at s = -2.5 and at s = 0, and g > 0,
so the thrust stays continuous through hover, descent and windmilling. Elements in this band are
flagged (`turbulent_wake`): the result there is empirical, not momentum theory.

Brackets. With phi0 = atan2(U_z, U_t) (where w = 0) and |V0| = hypot(U_z, U_t):
f(phi0) = -(B c cl(theta - phi0) / 2) |V0|, and at phi0 +- pi/2 (where W = 0 and w = +-|V0|)
f -> +-(4 pi r F |V0| q), with q > 0 there (q = 1 in hover, g(-1)/W -> infinity otherwise). So for
positive loading (cl(theta - phi0) > 0) the root lies in (phi0, phi0 + pi/2), for negative loading
in (phi0 - pi/2, phi0), for every arriving velocity, provided F > 0 (F is floored at 1e-6 at a
tip or hub station, where the root becomes cl = 0). Which root, where there are several, is
the rule of core/roots.py (docs/method.md section 2.2). The root is found by Chandrupatla's method
(inverse quadratic interpolation safeguarded by bisection), vectorised over every element.

Every formula and constant above is core/element.py's, per scalar; this module applies them to
arrays (element.*_loop) with the polar called on arrays, so any polar callable works here.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from coaxprop.airfoils.swept import swept_coefficients
from coaxprop.core import element as el
from coaxprop.core.element import (  # noqa: F401 - the constants, re-exported
    BAND_EDGE,
    F_FLOOR,
    LOSS_EXPONENT_ONE,
    TURBULENT_WAKE_MIN_F,
)


@dataclass
class Sections:
    """One BEMT problem on an array of elements; every array broadcasts to the elements' shape
    (..., n_azimuth, n_radius).

    r: radius [m]; chord [m]; pitch: twist + collective [rad]
    ux: arriving axial velocity U_z [m/s]; ut: tangential speed Omega r + U_theta [m/s]
    blades, radius [m], hub_radius [m]; polar: cl, cd = polar(alpha, reynolds, mach)
    density [kg/m^3], viscosity [m^2/s], speed_of_sound [m/s]; tip_loss, hub_loss: bool
    ur: arriving radial velocity U_r [m/s]; sweep: quarter-chord sweep, positive back [rad]
    (used only where sweep is non-zero: section_polar)
    uip: the in-plane freestream speed U_p that counts in the momentum mass flux [m/s] (module
    docstring; 0 in axial flow)
    gradient: the skewed wake's inflow factor G of each element (core/skew.py): the blade-element
    term of the residual is multiplied by G, so the momentum part of the induced velocity is w / G
    (1 without a gradient)
    """

    r: np.ndarray
    chord: np.ndarray
    pitch: np.ndarray
    ux: np.ndarray
    ut: np.ndarray
    blades: int
    radius: float
    hub_radius: float
    polar: Any  # cl, cd = polar(alpha, reynolds, mach)
    density: float = 1.225
    viscosity: float = 1.46e-5
    speed_of_sound: float = 340.3
    tip_loss: bool = True
    hub_loss: bool = True
    ur: np.ndarray | float = 0.0
    sweep: np.ndarray | float = 0.0
    uip: np.ndarray | float = 0.0
    gradient: np.ndarray | float = 1.0


def _flat(*xs):
    """The arrays broadcast to one shape, as flat contiguous float arrays, and that shape."""
    shape = np.broadcast_shapes(*(np.shape(x) for x in xs))
    return shape, [np.ascontiguousarray(np.broadcast_to(x, shape), dtype=float).ravel() for x in xs]


def loss_exponents(p: Sections):
    """(k_tip, k_hub) of every element (flat, like np.ravel of r broadcast to the elements): F =
    (2/pi) acos(exp(-k / sin|phi|)) for each; -1 where that loss is not applied."""
    _, (r,) = _flat(p.r)
    k_tip, k_hub = np.empty(r.size), np.empty(r.size)
    el.exponents_loop(r, float(p.blades), float(p.radius), float(p.hub_radius), bool(p.tip_loss),
                      bool(p.hub_loss), k_tip, k_hub)
    return k_tip, k_hub


def prandtl_loss(p: Sections, abs_sin_phi):
    """Prandtl's tip and hub loss factor with the local inflow angle (docs/method.md section 2.3):

    F_tip = (2/pi) acos(exp(-B (R - r) / (2 r sin|phi|))),
    F_hub = (2/pi) acos(exp(-B (r - R_hub) / (2 R_hub sin|phi|))),   F = F_tip F_hub >= 1e-6 (F_FLOOR).
    """
    k_tip, k_hub = loss_exponents(p)
    shape, (kt, kh, s) = _flat(np.reshape(k_tip, np.shape(p.r)), np.reshape(k_hub, np.shape(p.r)), abs_sin_phi)
    F = np.empty(s.size)
    el.loss_loop(kt, kh, s, F)
    return F.reshape(shape)


def section_polar(p: Sections, alpha, W):
    """cl, cd, reynolds, mach at angle of attack alpha [rad] and resultant speed W [m/s]: the polar
    at Re = W c / nu, M = W / a; where any section is swept, simple-sweep theory with the radial
    velocity (airfoils/swept.py; Re and Mach are then those of the normal component)."""
    if np.any(p.sweep):
        return swept_coefficients(p.polar, alpha, W, p.ur, p.sweep, p.chord, p.viscosity, p.speed_of_sound)
    if not getattr(p.polar, "uses_flow", True):  # spared computing Re and Mach at every step
        cl, cd = p.polar(alpha, None, None)
        return cl, cd, None, None
    reynolds = W * (p.chord / p.viscosity)
    mach = W * (1.0 / p.speed_of_sound)
    cl, cd = p.polar(alpha, reynolds, mach)
    return cl, cd, reynolds, mach


def _speeds(phi, p: Sections):
    W, w = np.empty(phi.size), np.empty(phi.size)
    el.speeds_loop(phi, p.ux, p.ut, W, w)
    return W, w


def _state(phi, p: Sections, k=None):
    """Everything at phi of a flat problem (every array the elements' size): (W, w, alpha, cl, cd,
    F, q, band, reynolds, mach); k: loss_exponents(p)."""
    k_tip, k_hub = loss_exponents(p) if k is None else k
    W, w = _speeds(phi, p)
    alpha = p.pitch - phi
    cl, cd, reynolds, mach = section_polar(p, alpha, np.maximum(W, el.W_FLOOR))
    n = phi.size
    F, q, band = np.empty(n), np.empty(n), np.empty(n, dtype=bool)
    el.state_loop(phi, p.ux, p.ut, p.uip, k_tip, k_hub, F, q, band)
    return W, w, alpha, cl, cd, F, q, band, reynolds, mach


def flat_residual(phi, p: Sections, k):
    """element.residual of a flat problem at phi (every array the elements' size) [m^2/s]."""
    W, _ = _speeds(phi, p)
    cl = section_polar(p, p.pitch - phi, np.maximum(W, el.W_FLOOR))[0]
    out = np.empty(phi.size)
    el.residual_loop(phi, np.ascontiguousarray(cl, dtype=float), p.r, p.chord, p.ux, p.ut, p.uip,
                     float(p.blades), k[0], k[1], p.gradient, out)
    return out


def flat(p: Sections, *extra):
    """The problem with its element arrays broadcast together (and with extra arrays) and
    flattened; returns (shape, flat problem, flat extras). The polar is left as it is."""
    names = ("r", "chord", "pitch", "ux", "ut", "ur", "sweep", "uip", "gradient")
    shape, arrays = _flat(*(getattr(p, n) for n in names), *extra)
    return shape, replace(p, **dict(zip(names, arrays[:len(names)]))), arrays[len(names):]


def residual(phi, p: Sections, k=None):
    """f(phi) = 4 pi r F q w - G (B c cl / 2) W [m^2/s] (module docstring), broadcast over phi and the
    element arrays; k: loss_exponents(p) of a flat p, or None."""
    shape, fp, (x,) = flat(p, phi)
    kk = loss_exponents(fp) if k is None or np.size(k[0]) != x.size else k
    return flat_residual(x, fp, kk).reshape(shape)


def brackets(p: Sections):
    """(lower, upper) angles [rad] that bracket the root of every element, and phi0, cl0, |V0|:
    [phi0, far end] or [far end, phi0], the far end a quarter turn less EPS_END from phi0 on the
    side of the loading's sign, that of G cl0 (module docstring). Arrays of the elements' shape."""
    shape, fp, _ = flat(p)
    phi0, cl0, V0 = _reference(fp)
    far = np.where(cl0 * fp.gradient >= 0.0, phi0 + el.HALF_BRACKET, phi0 - el.HALF_BRACKET)
    out = (np.minimum(phi0, far), np.maximum(phi0, far), phi0, cl0, V0)
    return tuple(np.reshape(x, shape) for x in out)


def _reference(fp: Sections):
    """phi0 = atan2(U_z, U_t) (w = 0 there), cl0 = cl(theta - phi0) at |V0|, |V0| of a flat problem."""
    phi0 = np.arctan2(fp.ux, fp.ut)
    V0 = np.hypot(fp.ux, fp.ut)
    cl0 = np.ascontiguousarray(section_polar(fp, fp.pitch - phi0, V0)[0], dtype=float)
    return phi0, cl0, V0


def first_guess(p: Sections, phi0, cl0, V0, k=None):
    """d, an estimate of phi - phi0 of every element of a flat problem (element.first_guess: the
    closed-form BEMT linearised about phi0). Only used to place the sub-brackets."""
    cl1 = section_polar(p, p.pitch - phi0 - el.SLOPE_STEP, V0)[0]
    k_tip, k_hub = loss_exponents(p) if k is None else k
    d = np.empty(phi0.size)
    el.first_guess_loop(phi0, cl0, np.ascontiguousarray(cl1, dtype=float), p.r, p.chord, float(p.blades),
                        k_tip, k_hub, p.gradient, d)
    return d
