"""Blade element momentum theory with swirl: the section residual, its bracketed root, the loads.

The induced velocity w is normal to the resultant velocity W at the blade (Betz; METHOD.md
section 2). With the arriving axial velocity U_z and tangential speed U_t = Omega r + U_theta,

    W = U_z sin(phi) + U_t cos(phi),      w = U_t sin(phi) - U_z cos(phi),     w_a = w cos(phi)

and momentum on the annulus equals the blade-element circulation. Written as one residual in the
inflow angle phi (the seed's eq. 14 divided by W, so the trivial root W = 0 is gone):

    f(phi) = 4 pi r F q w - (B c cl / 2) W,     q = |U_z + w_a| / W = |sin(phi)|

q is the momentum theory's mass-flux speed |U_z + w_a| over W. Momentum theory fails in the
turbulent-wake and vortex-ring states, where the rotor opposes the flow through it and
a = -w_a / U_z > 0.4 (a windmilling propeller; a rotor in axial descent). There the mass-flux speed
is taken from Buhl's empirical curve (NREL/TP-500-36834, 2005; F = 1 inside it, F multiplies the
momentum term as elsewhere) for 0.4 < a < 1, and from a cubic joining Buhl's value and slope at
a = 1 to the hover point (U_z = 0, q = |sin phi|) for a > 1. Written with s = U_z / w_a in (-2.5, 0):

    |U_z + w_a| -> |w_a| g(s),  g = 2/9 s^2 + 1/9 s + 7/18  (s <= -1),
                                g = 1/2 - t/3 + 7/6 t^2 - t^3/3, t = s + 1  (s > -1)

g joins the momentum value |1 + s| with a continuous slope at s = -2.5 and at s = 0, and g > 0,
so the thrust stays continuous through hover, descent and windmilling. Elements in this band are
flagged (`turbulent_wake`): the result there is empirical, not momentum theory.

Brackets. With phi0 = atan2(U_z, U_t) (where w = 0) and |V0| = hypot(U_z, U_t):
f(phi0) = -(B c cl(theta - phi0) / 2) |V0|, and at phi0 +- pi/2 (where W = 0 and w = +-|V0|)
f -> +-(4 pi r F |V0| q), with q > 0 there (q = 1 in hover, g(-1)/W -> infinity otherwise). So for
positive loading (cl(theta - phi0) > 0) the root lies in (phi0, phi0 + pi/2), for negative loading
in (phi0 - pi/2, phi0), for every arriving velocity, provided F > 0 (F is floored at 1e-12 at a
tip or hub station, where the root becomes cl = 0). The root is found by Chandrupatla's method
(inverse quadratic interpolation safeguarded by bisection), vectorised over every element.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ConvergenceError
from .swept_sections import swept_coefficients

F_FLOOR = 1e-12
BAND_EDGE = -2.5  # s = U_z / w_a at a = 0.4, where Buhl's curve leaves momentum theory
_EPS_END = 1e-9  # bracket ends sit this fraction of pi/2 inside the W = 0 angle


@dataclass(frozen=True)
class Sections:
    """One BEMT problem on an array of elements; every array broadcasts to the elements' shape
    (..., n_azimuth, n_radius).

    r: radius [m]; chord [m]; pitch: twist + collective [rad]
    ux: arriving axial velocity U_z [m/s]; ut: tangential speed Omega r + U_theta [m/s]
    blades, radius [m], hub_radius [m]; polar: cl, cd = polar(alpha, reynolds, mach)
    density [kg/m^3], viscosity [m^2/s], speed_of_sound [m/s]; tip_loss, hub_loss: bool
    ur: arriving radial velocity U_r [m/s]; sweep: quarter-chord sweep, positive back [rad]
    (used only where sweep is non-zero: section_polar)
    """

    r: np.ndarray
    chord: np.ndarray
    pitch: np.ndarray
    ux: np.ndarray
    ut: np.ndarray
    blades: int
    radius: float
    hub_radius: float
    polar: object
    density: float = 1.225
    viscosity: float = 1.46e-5
    speed_of_sound: float = 340.3
    tip_loss: bool = True
    hub_loss: bool = True
    ur: np.ndarray = 0.0
    sweep: np.ndarray = 0.0


@dataclass(frozen=True)
class SectionSolution:
    """The converged state of every element (arrays of the elements' shape).

    phi: inflow angle [rad]; alpha: angle of attack [rad]; W: resultant speed [m/s];
    w: induced speed normal to W [m/s] (axial part w cos(phi), swirl part w sin(phi));
    cl, cd; F: loss factor; q: mass-flux speed over W (|sin(phi)| outside the turbulent-wake band);
    reynolds, mach; dT: thrust per unit span, all blades [N/m]; dQ: torque per unit span [N m/m];
    turbulent_wake: element in the empirical band; converged: root found to tolerance
    """

    phi: np.ndarray
    alpha: np.ndarray
    W: np.ndarray
    w: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    F: np.ndarray
    q: np.ndarray
    reynolds: np.ndarray
    mach: np.ndarray
    dT: np.ndarray
    dQ: np.ndarray
    turbulent_wake: np.ndarray
    converged: np.ndarray


def prandtl_loss(p: Sections, abs_sin_phi):
    """Prandtl's tip and hub loss factor with the local inflow angle (METHOD.md section 2):

    F_tip = (2/pi) acos(exp(-B (R - r) / (2 r sin|phi|))),
    F_hub = (2/pi) acos(exp(-B (r - R_hub) / (2 R_hub sin|phi|))),   F = F_tip F_hub >= 1e-12.
    """
    s = np.maximum(abs_sin_phi, 1e-300)
    F = 1.0
    if p.tip_loss:
        k = p.blades * np.maximum(p.radius - p.r, 0.0) / (2.0 * p.r)
        F = (2.0 / np.pi) * np.arccos(np.exp(-k / s))
    if p.hub_loss and p.hub_radius > 0.0:
        k = p.blades * np.maximum(p.r - p.hub_radius, 0.0) / (2.0 * p.hub_radius)
        F = F * (2.0 / np.pi) * np.arccos(np.exp(-k / s))
    return np.maximum(F, F_FLOOR)


def turbulent_wake_g(s):
    """Mass-flux speed |U_z + w_a| / |w_a| in the band -2.5 < s = U_z / w_a < 0 (module docstring)."""
    t = s + 1.0
    buhl = (2.0 / 9.0) * s * s + s / 9.0 + 7.0 / 18.0
    cubic = 0.5 + t * (-1.0 / 3.0 + t * (7.0 / 6.0 - t / 3.0))
    return np.where(s <= -1.0, buhl, cubic)


def section_polar(p: Sections, alpha, W):
    """cl, cd, reynolds, mach at angle of attack alpha [rad] and resultant speed W [m/s]: the polar
    at Re = W c / nu, M = W / a; where any section is swept, simple-sweep theory with the radial
    velocity (swept_sections.py; Re and Mach are then those of the normal component)."""
    if np.any(p.sweep):
        return swept_coefficients(p.polar, alpha, W, p.ur, p.sweep, p.chord, p.viscosity, p.speed_of_sound)
    reynolds = W * p.chord / p.viscosity
    mach = W / p.speed_of_sound
    cl, cd = p.polar(alpha, reynolds, mach)
    return cl, cd, reynolds, mach


def _state(phi, p: Sections):
    """Everything at phi: (W, w, alpha, cl, cd, F, q, band, reynolds, mach)."""
    sin, cos = np.sin(phi), np.cos(phi)
    W = p.ux * sin + p.ut * cos
    w = p.ut * sin - p.ux * cos
    alpha = p.pitch - phi
    Wpos = np.maximum(W, 1e-300)
    cl, cd, reynolds, mach = section_polar(p, alpha, Wpos)
    abs_sin = np.abs(sin)
    F = prandtl_loss(p, abs_sin)
    wa = w * cos
    band = (p.ux * wa < 0.0) & (np.abs(p.ux) < -BAND_EDGE * np.abs(wa))
    q = abs_sin
    if np.any(band):
        s = np.where(band, p.ux / np.where(band, wa, 1.0), 0.0)
        q = np.where(band, np.abs(wa) * turbulent_wake_g(s) / Wpos, abs_sin)
    return W, w, alpha, cl, cd, F, q, band, reynolds, mach


def residual(phi, p: Sections):
    """f(phi) = 4 pi r F q w - (B c cl / 2) W [m^2/s] (module docstring)."""
    W, w, _, cl, _, F, q, *_ = _state(phi, p)
    return 4.0 * np.pi * p.r * F * q * w - 0.5 * p.blades * p.chord * cl * W


def brackets(p: Sections):
    """(lower, upper) angles [rad] that bracket the root of every element, and phi0."""
    phi0 = np.arctan2(p.ux, p.ut)
    V0 = np.hypot(p.ux, p.ut)
    cl0 = section_polar(p, p.pitch - phi0, V0)[0]
    half = 0.5 * np.pi * (1.0 - _EPS_END)
    positive = cl0 >= 0.0
    lower = np.where(positive, phi0, phi0 - half)
    upper = np.where(positive, phi0 + half, phi0)
    return lower, upper, phi0


def chandrupatla(f, a, b, fa, fb, xtol=1e-12, maxiter=100):
    """Vectorised Chandrupatla root finder on brackets [a, b] with f(a) f(b) <= 0.

    Returns (root, converged). Inverse quadratic interpolation where it is safe, bisection
    otherwise (Chandrupatla 1997; the form of Scherer, Computational Physics, 2010).
    """
    t = np.full(np.shape(a), 0.5)
    c, fc = b, fb
    xm = np.where(np.abs(fa) < np.abs(fb), a, b)
    done = (fa == 0.0) | (fb == 0.0)
    for _ in range(maxiter):
        xt = a + t * (b - a)
        ft = f(xt)
        same = np.sign(ft) == np.sign(fa)
        c, fc, b, fb = (np.where(same, a, b), np.where(same, fa, fb),
                        np.where(same, b, a), np.where(same, fb, fa))
        a, fa = xt, ft
        small = np.abs(fa) < np.abs(fb)
        xm_new = np.where(small, a, b)
        fm = np.where(small, fa, fb)
        xm = np.where(done, xm, xm_new)
        tol = 4.0 * np.finfo(float).eps * np.abs(xm) + xtol
        width = np.abs(b - c)
        tlim = tol / np.maximum(width, 1e-300)
        done = done | (tlim > 0.5) | (fm == 0.0)
        if np.all(done):
            break
        xi = (a - b) / np.where(c == b, 1.0, c - b)
        ph = (fa - fb) / np.where(fc == fb, 1.0, fc - fb)
        iqi = (ph * ph < xi) & ((1.0 - ph) ** 2 < 1.0 - xi)
        with np.errstate(divide="ignore", invalid="ignore"):
            t_iqi = (fa / (fb - fa) * fc / (fb - fc)
                     + (c - a) / (b - a) * fa / (fc - fa) * fb / (fc - fb))
        t = np.where(iqi & np.isfinite(t_iqi), t_iqi, 0.5)
        t = np.clip(t, tlim, 1.0 - tlim)
    return xm, done


def solve_sections(p: Sections, xtol: float = 1e-12, maxiter: int = 100) -> SectionSolution:
    """Solve every element's residual by its bracketed root and compute the loads there:

    dT/dr = B (rho/2) W^2 c (cl cos(phi) - cd sin(phi)),
    dQ/dr = B (rho/2) W^2 c (cl sin(phi) + cd cos(phi)) r.
    """
    shape = np.broadcast_shapes(*(np.shape(x) for x in (p.r, p.chord, p.pitch, p.ux, p.ut)))
    lower, upper, phi0 = (np.broadcast_to(x, shape) for x in brackets(p))
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        f = lambda x: residual(x, p)  # noqa: E731
        fa, fb = f(lower), f(upper)
        bracketed = (np.sign(fa) * np.sign(fb) <= 0.0) & np.isfinite(fa) & np.isfinite(fb)
        phi, ok = chandrupatla(f, lower, upper, fa, fb, xtol=xtol, maxiter=maxiter)
        W, w, alpha, cl, cd, F, q, band, reynolds, mach = _state(phi, p)
        k = 0.5 * p.density * p.blades * W * W * p.chord
        sin, cos = np.sin(phi), np.cos(phi)
        dT = k * (cl * cos - cd * sin)
        dQ = k * (cl * sin + cd * cos) * p.r
    converged = ok & bracketed & np.isfinite(phi) & np.isfinite(dT) & np.isfinite(dQ)
    return SectionSolution(phi=phi, alpha=alpha, W=W, w=w, cl=cl, cd=cd, F=F, q=q,
                           reynolds=reynolds, mach=mach, dT=dT, dQ=dQ,
                           turbulent_wake=band, converged=converged)


def momentum_loads(p: Sections, s: SectionSolution):
    """Loads per unit span in the seed's momentum form (eqs. 33, 34), [N/m] and [N m/m]:

    dT/dr = rho [4 pi r F h w cos(phi) - (B c cd / 2) W^2 sin(phi)],
    dQ/dr = rho [4 pi r F h w sin(phi) + (B c cd / 2) W^2 cos(phi)] r,   h = q W = |U_z + w_a|.

    At convergence these equal the blade-element loads of solve_sections.
    """
    h = s.q * s.W
    drag = 0.5 * p.blades * p.chord * s.cd * s.W ** 2
    dT = p.density * (4.0 * np.pi * p.r * s.F * h * s.w * np.cos(s.phi) - drag * np.sin(s.phi))
    dQ = p.density * (4.0 * np.pi * p.r * s.F * h * s.w * np.sin(s.phi) + drag * np.cos(s.phi)) * p.r
    return dT, dQ


def require_converged(s: SectionSolution, what: str, r=None):
    """Raise ConvergenceError naming the first failed element."""
    if np.all(s.converged):
        return
    bad = np.argwhere(~np.asarray(s.converged))
    n = len(bad)
    where = tuple(int(i) for i in bad[0])
    detail = f" at r = {float(np.broadcast_to(r, s.phi.shape)[where]):.6g} m" if r is not None else ""
    raise ConvergenceError(f"{what}: {n} blade element(s) did not converge (first: element {where}{detail})")
