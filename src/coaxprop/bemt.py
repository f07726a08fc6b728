"""Blade element momentum theory with swirl: the section residual, its bracketed root, the loads.

The induced velocity w is normal to the resultant velocity W at the blade (Betz; METHOD.md
section 2). With the arriving axial velocity U_z and tangential speed U_t = Omega r + U_theta,

    W = U_z sin(phi) + U_t cos(phi),      w = U_t sin(phi) - U_z cos(phi),     w_a = w cos(phi)

and momentum on the annulus equals the blade-element circulation. Written as one residual in the
inflow angle phi (the seed's eq. 14 divided by W, so the trivial root W = 0 is gone):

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
leaves it out (METHOD.md section 2 as written, the seed's equations). Momentum theory fails in the
turbulent-wake and vortex-ring states, where the rotor opposes the flow through it and
a = -w_a / U_z > 0.4 (a windmilling propeller; a rotor in axial descent). There the mass-flux speed
is taken from Buhl's empirical curve (NREL/TP-500-36834, 2005; F = 1 inside it, F multiplies the
momentum term as elsewhere) for 0.4 < a < 1, and from a cubic joining Buhl's value and slope at
a = 1 to the hover point (U_z = 0, q = |sin phi|) for a > 1 (U_p added in quadrature as above). Written with s = U_z / w_a in (-2.5, 0):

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
tip or hub station, where the root becomes cl = 0). The root is found by Chandrupatla's method
(inverse quadratic interpolation safeguarded by bisection), vectorised over every element.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from . import kernel
from .errors import ConvergenceError
from .swept_sections import swept_coefficients

F_FLOOR = 1e-6  # the loss factor of a station exactly at the tip or hub (it carries no momentum)
TURBULENT_WAKE_MIN_F = 1e-5  # elements with less loss factor than this are not flagged (see _solve_flat)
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
    uip: the in-plane freestream speed U_p that counts in the momentum mass flux [m/s] (module
    docstring; 0 in axial flow)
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
    uip: np.ndarray = 0.0


@dataclass(frozen=True)
class SectionSolution:
    """The converged state of every element (arrays of the elements' shape).

    phi: inflow angle [rad]; alpha: angle of attack [rad]; W: resultant speed [m/s];
    w: induced speed normal to W [m/s] (axial part w cos(phi), swirl part w sin(phi));
    cl, cd; F: loss factor; q: mass-flux speed over W (|sin(phi)| outside the turbulent-wake band
    in axial flow);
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
    F_hub = (2/pi) acos(exp(-B (r - R_hub) / (2 R_hub sin|phi|))),   F = F_tip F_hub >= 1e-6 (F_FLOOR).
    """
    return _loss(loss_exponents(p), abs_sin_phi)


def loss_exponents(p: Sections):
    """(k_tip, k_hub): F = (2/pi) acos(exp(-k / sin|phi|)) for each; None where not applied."""
    with np.errstate(over="ignore"):
        return _loss_exponents(p)


def _loss_exponents(p: Sections):
    k_tip = p.blades * np.maximum(p.radius - p.r, 0.0) / (2.0 * p.r) if p.tip_loss else None
    k_hub = (p.blades * np.maximum(p.r - p.hub_radius, 0.0) / (2.0 * p.hub_radius)
             if p.hub_loss and p.hub_radius > 0.0 else None)
    return k_tip, k_hub


def _loss(k, abs_sin_phi):
    k_tip, k_hub = k
    inv = 1.0 / np.maximum(abs_sin_phi, 1e-300)
    F = np.ones(np.shape(abs_sin_phi))  # no loss applied: F = 1 on every element
    for kk in (k_tip, k_hub):
        if kk is not None:
            F = F * _loss_factor(kk * inv)
    return np.maximum(F, F_FLOOR)


LOSS_EXPONENT_ONE = 37.0  # (2/pi) acos(exp(-x)) rounds to 1 for x above this (exp(-37) = 8.5e-17)


def _loss_factor(x):
    """(2/pi) acos(exp(-x)), exactly 1 where x > LOSS_EXPONENT_ONE (the compiled kernel skips the
    transcendental functions there; both paths use the same rule)."""
    return np.where(x > LOSS_EXPONENT_ONE, 1.0, (2.0 / np.pi) * np.arccos(np.exp(-np.minimum(x, 1e300))))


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
    if not getattr(p.polar, "uses_flow", True):  # spared computing Re and Mach at every step
        cl, cd = p.polar(alpha, None, None)
        return cl, cd, None, None
    reynolds = W * (p.chord / p.viscosity)
    mach = W * (1.0 / p.speed_of_sound)
    cl, cd = p.polar(alpha, reynolds, mach)
    return cl, cd, reynolds, mach


def _state(phi, p: Sections, k=None):
    """Everything at phi: (W, w, alpha, cl, cd, F, q, band, reynolds, mach); k: loss_exponents(p)."""
    sin, cos = np.sin(phi), np.cos(phi)
    W = p.ux * sin + p.ut * cos
    w = p.ut * sin - p.ux * cos
    alpha = p.pitch - phi
    Wpos = np.maximum(W, 1e-300)
    cl, cd, reynolds, mach = section_polar(p, alpha, Wpos)
    abs_sin = np.abs(sin)
    F = _loss(loss_exponents(p) if k is None else k, abs_sin)
    wa = w * cos
    band = (p.ux * wa < 0.0) & (np.abs(p.ux) < -BAND_EDGE * np.abs(wa))
    q = abs_sin
    if np.any(band):
        s = np.where(band, p.ux / np.where(band, wa, 1.0), 0.0)
        q = np.where(band, np.abs(wa) * turbulent_wake_g(s) / Wpos, abs_sin)
    if np.any(p.uip):
        q = np.sqrt(q * q + (p.uip / Wpos) ** 2)  # Glauert: the resultant speed's mass flux
    return W, w, alpha, cl, cd, F, q, band, reynolds, mach


def residual(phi, p: Sections, k=None):
    """f(phi) = 4 pi r F q w - (B c cl / 2) W [m^2/s] (module docstring); k: loss_exponents(p)."""
    W, w, _, cl, _, F, q, *_ = _state(phi, p, k)
    return (4.0 * np.pi) * p.r * F * q * w - (0.5 * p.blades) * p.chord * cl * W


def brackets(p: Sections):
    """(lower, upper) angles [rad] that bracket the root of every element, and phi0."""
    phi0 = np.arctan2(p.ux, p.ut)
    V0 = np.hypot(p.ux, p.ut)
    cl0 = section_polar(p, p.pitch - phi0, V0)[0]
    half = 0.5 * np.pi * (1.0 - _EPS_END)
    positive = cl0 >= 0.0
    lower = np.where(positive, phi0, phi0 - half)
    upper = np.where(positive, phi0 + half, phi0)
    return lower, upper, phi0, cl0, V0


def first_guess(p: Sections, phi0, cl0, V0):
    """An estimate of phi - phi0 from the residual linearised about phi0 (small induced angle d,
    cl = cl0 - a d, W = |V0|, F from the estimate itself): the classical closed-form BEMT,
    4 pi r F cos(phi0) d^2 + (4 pi r F sin(phi0) + B c a / 2) d - B c cl0 / 2 = 0.
    Only used to narrow the bracket; the root itself comes from the bracketed search."""
    step = 1e-3
    cl1 = section_polar(p, p.pitch - phi0 - step, V0)[0]
    a = np.maximum((cl0 - cl1) / step, 0.5)
    half_bc = 0.5 * p.blades * p.chord
    c = half_bc * cl0
    d = 0.0
    for _ in range(4):
        F = prandtl_loss(p, np.abs(np.sin(phi0 + d)))
        k = 4.0 * np.pi * p.r * F
        A, b = k * np.cos(phi0), k * np.sin(phi0) + half_bc * a
        disc = b * b + 4.0 * A * c
        root = 2.0 * c / (b + np.sign(c) * np.sqrt(np.maximum(disc, 0.0)))
        d = np.clip(np.where((disc > 0.0) & (b > 0.0), root, c / np.maximum(np.abs(b), 1e-30)), -1.2, 1.2)
    return d


def narrowed_brackets(f, p: Sections, lower, upper, phi0, cl0, V0, phi_guess=None):
    """Brackets narrowed around a first guess phi0 + d: f is evaluated at phi0 + m d for a few
    factors m (0.7 and 1.4 about the closed-form guess, and 0.99, 0.9999, 1.0001 and 1.01 about a
    given guess, e.g. the previous solution in a coupled iteration), clipped inside the full
    bracket, and the sub-interval where f changes sign is kept. Always a valid bracket, since
    f(phi0) = -(B c cl0 / 2) |V0| and f at the full bracket's far end have opposite signs (f < 0
    at the lower end in both cases: at phi0 for positive loading, at phi0 - pi/2, where
    w = -|V0|, for negative loading). Returns (a, b, f(a), f(b)); f at the far end is evaluated
    only where it is used."""
    d = first_guess(p, phi0, cl0, V0)
    pts = phi0 + np.multiply.outer((0.7, 1.4), d)
    if phi_guess is not None:
        pts = np.vstack([pts, phi0 + np.multiply.outer((0.99, 0.9999, 1.0001, 1.01), phi_guess - phi0)])
    pts = np.sort(np.clip(pts, lower, upper), axis=0)
    k, n = pts.shape
    fp = f(pts.ravel(), np.tile(np.arange(n), k)).reshape(k, n)
    f0 = -0.5 * p.blades * p.chord * cl0 * V0  # f(phi0): w = 0, W = |V0|
    positive = cl0 >= 0.0
    fl = np.where(positive, f0, np.nan)  # the far end's value, filled in below where needed
    fu = np.where(positive, np.nan, f0)
    nonneg = fp >= 0.0
    j = np.where(nonneg.any(axis=0), np.argmax(nonneg, axis=0), k)  # first point with f >= 0
    cols = np.arange(n)
    need_l, need_u = (j == 0) & ~positive, (j == k) & positive
    for need, ends, values in ((need_l, lower, fl), (need_u, upper, fu)):
        i = np.flatnonzero(need)
        if i.size:
            values[i] = f(ends[i], i)
    ext = np.vstack([lower, pts, upper])  # points with the ends: bracket [ext[j], ext[j + 1]]
    fext = np.vstack([fl, fp, fu])
    return ext[j, cols], ext[j + 1, cols], fext[j, cols], fext[j + 1, cols]


COMPACT_ABOVE = 2048  # element count above which converged elements leave the working set


def chandrupatla(f, a, b, fa, fb, xtol=1e-12, maxiter=100):
    """Vectorised Chandrupatla root finder on flat brackets [a, b] with f(a) f(b) <= 0.

    f(x, idx) evaluates the function of the elements idx (an index array, or None for all).
    Returns (root, converged). Inverse quadratic interpolation where it is safe, bisection
    otherwise (Chandrupatla 1997; the form of Scherer, Computational Physics, 2010). In large
    problems converged elements leave the working set, so the slowest few do not cost a full
    sweep; small ones (where NumPy's call overhead dominates) iterate every element, each keeping
    its first converged root. Call with floating-point errors silenced (np.errstate).
    """
    root = np.where(np.abs(fa) < np.abs(fb), a, b)
    converged = (fa == 0.0) | (fb == 0.0)
    compact = root.size > COMPACT_ABOVE
    idx = np.flatnonzero(~converged) if compact else None
    if compact:
        a, b, fa, fb = a[idx], b[idx], fa[idx], fb[idx]
    c, fc = b, fb
    t = 0.5
    tol = 4.0 * np.finfo(float).eps * np.abs(a) + xtol
    full = True if idx is None else idx.size == root.size
    for _ in range(maxiter):
        if compact and idx.size == 0:
            break
        xt = a + t * (b - a)
        ft = f(xt, None if full else idx)
        same = (ft > 0.0) == (fa > 0.0)
        c, fc, b, fb = (np.where(same, a, b), np.where(same, fa, fb),
                        np.where(same, b, a), np.where(same, fb, fa))
        a, fa = xt, ft
        xm = np.where(np.abs(fa) < np.abs(fb), a, b)
        tlim = tol / np.abs(b - c)
        done = (tlim > 0.5) | (fa == 0.0)
        if not compact:
            root = np.where(done & ~converged, xm, root)
            converged |= done
            if converged.all():
                break
        elif done.any():
            root[idx[done]] = xm[done]
            converged[idx[done]] = True
            keep = ~done
            idx, a, b, c, fa, fb, fc, tol, tlim = (x[keep] for x in (idx, a, b, c, fa, fb, fc, tol, tlim))
            full = False
            if idx.size == 0:
                break
        xi = (a - b) / (c - b)
        ph = (fa - fb) / (fc - fb)
        iqi = (ph * ph < xi) & ((1.0 - ph) ** 2 < 1.0 - xi)
        t_iqi = fa / (fb - fa) * fc / (fb - fc) + (c - a) / (b - a) * fa / (fc - fa) * fb / (fc - fb)
        t = np.minimum(np.maximum(np.where(iqi, t_iqi, 0.5), tlim), 1.0 - tlim)
    return root, converged


def bind_polar(polar, r_R):
    """The polar as called for elements at r_R (an array shaped like the elements): a polar that
    varies along the blade (several airfoils, blended by position) provides `at_radii(r_R)`,
    returning a callable bound to those elements; a single polar is used as it is."""
    at = getattr(polar, "at_radii", None)
    return at(np.asarray(r_R)) if at is not None else polar


def flatten(p: Sections) -> Sections:
    """The problem with every element array broadcast to the elements' shape and flattened, and
    the polar bound to each element's radius."""
    shape = np.broadcast_shapes(*(np.shape(x) for x in (p.r, p.chord, p.pitch, p.ux, p.ut)))
    flat = {k: np.ascontiguousarray(np.broadcast_to(getattr(p, k), shape), dtype=float).ravel()
            for k in ("r", "chord", "pitch", "ux", "ut", "ur", "sweep", "uip")}
    return replace(p, polar=bind_polar(p.polar, flat["r"] / p.radius), **flat)


def subset(p: Sections, polar, idx) -> Sections:
    """The flat problem restricted to the elements idx (polar: the unbound polar)."""
    r = p.r[idx]
    return replace(p, r=r, chord=p.chord[idx], pitch=p.pitch[idx], ux=p.ux[idx], ut=p.ut[idx],
                   ur=p.ur[idx], sweep=p.sweep[idx], uip=p.uip[idx], polar=bind_polar(polar, r / p.radius))


CHUNK = 16384  # elements solved together: large enough to amortise NumPy's call overhead,
               # small enough for the working arrays to stay in cache (measured 3x faster than
               # one pass over 500,000 elements)


def solve_sections(p: Sections, xtol: float = 1e-12, maxiter: int = 100, phi_guess=None) -> SectionSolution:
    """Solve every element's residual by its bracketed root and compute the loads there:

    dT/dr = B (rho/2) W^2 c (cl cos(phi) - cd sin(phi)),
    dQ/dr = B (rho/2) W^2 c (cl sin(phi) + cd cos(phi)) r.

    p.polar is the blade's polar, unbound (see bind_polar). Arrays broadcast to the elements'
    shape (..., n_azimuth, n_radius); the solution has that shape. phi_guess (that shape, or
    None) narrows the first bracket; it never changes the root.
    """
    shape = np.broadcast_shapes(*(np.shape(x) for x in (p.r, p.chord, p.pitch, p.ux, p.ut)))
    fp = flatten(p)
    n = fp.r.size
    guess = None
    if phi_guess is not None and np.shape(phi_guess) == shape:
        guess = np.ravel(phi_guess)
    if n <= CHUNK or (not np.any(fp.sweep) and kernel.supports(fp.polar, n)):
        # the compiled kernel where it applies (it gives the same roots, on all cores for large
        # problems); else NumPy in chunks
        out = _solve_flat(fp, p.polar, xtol, maxiter, guess, compiled=True)
    else:
        parts = [_solve_flat(subset(fp, p.polar, slice(i, i + CHUNK)), p.polar, xtol, maxiter,
                             None if guess is None else guess[i:i + CHUNK])
                 for i in range(0, n, CHUNK)]
        out = {k: np.concatenate([part[k] for part in parts]) for k in parts[0]}
    return SectionSolution(**{name: np.reshape(v, shape) for name, v in out.items()})


def _solve_flat(fp: Sections, polar, xtol, maxiter, phi_guess=None, compiled=False) -> dict:
    """solve_sections on a flat problem whose polar is bound (polar: the unbound one)."""
    k = loss_exponents(fp)

    def f(x, idx=None):
        if idx is None:
            return residual(x, fp, k)
        return residual(x, subset(fp, polar, idx), tuple(None if e is None else e[idx] for e in k))

    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        if compiled and not np.any(fp.sweep) and kernel.supports(fp.polar, fp.r.size):
            phi, ok = kernel.solve_roots(fp.r, fp.chord, fp.pitch, fp.ux, fp.ut, fp.blades, fp.radius,
                                         fp.hub_radius, fp.tip_loss, fp.hub_loss, fp.polar, xtol, maxiter,
                                         phi_guess, fp.viscosity, fp.speed_of_sound, fp.uip)
            bracketed = True
        else:
            lower, upper, phi0, cl0, V0 = brackets(fp)
            a, b, fa, fb = narrowed_brackets(f, fp, lower, upper, phi0, cl0, V0, phi_guess)
            bracketed = (np.sign(fa) * np.sign(fb) <= 0.0) & np.isfinite(fa) & np.isfinite(fb)
            phi, ok = chandrupatla(f, a, b, fa, fb, xtol=xtol, maxiter=maxiter)
        W, w, alpha, cl, cd, F, q, band, reynolds, mach = _state(phi, fp, k)
        if reynolds is None:
            reynolds, mach = W * fp.chord / fp.viscosity, W / fp.speed_of_sound
        kk = 0.5 * fp.density * fp.blades * W * W * fp.chord
        sin, cos = np.sin(phi), np.cos(phi)
        dT = kk * (cl * cos - cd * sin)
        dQ = kk * (cl * sin + cd * cos) * fp.r
    converged = ok & bracketed & np.isfinite(phi) & np.isfinite(dT) & np.isfinite(dQ)
    # a station at the tip or hub (F floored) carries no momentum: its root is cl = 0 and its
    # blade induced velocity says nothing about the momentum state, so it is never flagged
    band = band & (F > TURBULENT_WAKE_MIN_F)
    return dict(phi=phi, alpha=alpha, W=W, w=w, cl=cl, cd=cd, F=F, q=q, reynolds=reynolds, mach=mach,
                dT=dT, dQ=dQ, turbulent_wake=band, converged=converged)


def momentum_loads(p: Sections, s: SectionSolution):
    """Loads per unit span in the seed's momentum form (eqs. 33, 34), [N/m] and [N m/m]:

    dT/dr = rho [4 pi r F h w cos(phi) - (B c cd / 2) W^2 sin(phi)],
    dQ/dr = rho [4 pi r F h w sin(phi) + (B c cd / 2) W^2 cos(phi)] r,   h = q W (the mass-flux speed).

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
