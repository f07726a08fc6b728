"""A coaxial pair coupled through prescribed vortex wakes (`[coaxial] interference = "vortex_wake"`).

Each rotor is a lifting line in BOTH wakes: its own (so its self-induction is the wake's, not
momentum theory's, and nothing is counted twice) and the other rotor's, by Biot-Savart
(docs/vortex-wake.md). The upper rotor sits at z = 0, the lower a spacing downstream; each wake
starts at its own rotor's plane. Relative phase: for a counter-rotating pair (or any pair whose
blades' relative position sweeps) each rotor's influence on the other is averaged over `phases`
positions across one blade passage (induction.py); a co-rotating pair at one rpm and blade count is
steady in the rotating frame, solved at its index angle (the lower blades that angle behind the
upper's, in the direction of rotation).

Each pass builds both wakes from the rotors' current CT, circulation peak and convection ratio
(climb plus the other rotor's mean induced axial velocity over this rotor's disk, Landgrebe's
convection term; geometry.py), then solves the circulations and the trim in these frozen wakes
(Newton on the trim variables, forward-difference sensitivities), until CT and the convection of
both wakes change by less than the tolerance (relative; 1e-3 of the hover inflow for the convection).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from coaxprop.core.inflow import Environment, FlightState
from coaxprop.core.rotor import Rotor
from coaxprop.coupling.coaxial.fields import place_lower
from coaxprop.coupling.coaxial.options import CoaxialOptions, CoaxialSolution
from coaxprop.coupling.coaxial.trim import _Trim
from coaxprop.coupling.coaxial.wake import Contraction
from coaxprop.coupling.vortex.fixed_point import Anderson
from coaxprop.coupling.vortex.geometry import crossing, tip_contraction
from coaxprop.coupling.vortex.induction import influence_on, phase_azimuths
from coaxprop.coupling.vortex.lifting_line import layout, solve_circulation, thrust_coefficient, totals
from coaxprop.coupling.vortex.rotor import axial_speed, first_guess, make_wake, rotor_solution, shape_of
from coaxprop.coupling.vortex.wake import WakeNumerics
from coaxprop.errors import CaseError, ConvergenceError

TRIM_ITERATIONS = 30


GEOMETRY_TOLERANCE = 1e-6  # the wake geometry's parameters settle to this (relative; the circulation's shape, which
# sets the force-free far wake, lags one pass and creeps below it slowly), the trim to 1e-3 of it


TRIM_TOLERANCE = 1e-12


CROSS_SUBPOINTS = 4  # the upper wake is felt on the lower blades as the mean over this many radii across each panel


@dataclass(frozen=True)
class VortexCoaxialSolution(CoaxialSolution):
    """A CoaxialSolution of the vortex-wake coupling; contraction.r_c_R is where the upper tip vortex
    crosses the lower plane. Also: Landgrebe's r_c at the upper rotor's CT alone (the momentum model's
    prescription), the convection ratios of both wakes, the index angle [rad] (None: phase-averaged)
    and the circulations [m^2/s] at the lifting lines' control radii [m]."""

    landgrebe_r_c_R: float = math.nan
    convection: tuple = (0.0, 0.0)
    index_angle: float | None = None
    gamma: dict = field(default_factory=dict)


def numerics_of(o: CoaxialOptions) -> WakeNumerics:
    return WakeNumerics(turns=o.wake_turns, per_turn=o.wake_segments_per_turn, core_radius_c=o.core_radius_c,
                        phases=o.wake_phases)


def steady_pair(upper: Rotor, lower: Rotor) -> bool:
    """Co-rotating at one rpm with equal blade counts: steady in the rotating frame."""
    return (upper.rotation == lower.rotation and upper.blade.blades == lower.blade.blades
            and abs(upper.rpm - lower.rpm) <= 1e-12 * upper.rpm)


def solve_vortex_coaxial(upper: Rotor, lower: Rotor, options: CoaxialOptions, state: FlightState = FlightState(),
                         environment: Environment = Environment()) -> VortexCoaxialSolution:
    """Solve a coaxial pair coupled by prescribed vortex wakes, trimmed as the momentum model trims.

    Parameters
    ----------
    upper, lower : Rotor
        The pair; the lower rotor is placed ``options.spacing`` [m] downstream on the upper's axis.
    options : CoaxialOptions
        Spacing [m], trim (torque balance, total thrust [N], by collective or rpm), tolerance, and the
        vortex wake's numerics (turns, segments per turn, core radius, phases, panels, index angle [rad]).
    state : FlightState
        Hover or axial climb (else CaseError naming coaxial.interference).
    environment : Environment

    Returns
    -------
    VortexCoaxialSolution

    Raises
    ------
    CaseError
        Oblique flight, an index angle where the pair is not steady, an unreachable trim.
    ConvergenceError
        If the circulations, the trim or the wake geometry do not settle.
    """
    key = "coaxial.interference"
    climb = axial_speed(upper, state, key)
    lower = place_lower(upper, lower, options.spacing)
    steady = steady_pair(upper, lower)
    if options.index_angle is not None and not steady:
        raise CaseError("coaxial.index_angle_deg", "an index angle applies to a co-rotating pair at one rpm and "
                        "blade count (steady in the rotating frame); a counter-rotating pair's relative phase sweeps "
                        f"and is averaged (got rotations {upper.rotation!r} and {lower.rotation!r}, rpm {upper.rpm:g} "
                        f"and {lower.rpm:g})")
    index = (options.index_angle or 0.0) if steady else None
    trim = _Trim(upper, lower, options, state, environment)
    numerics = numerics_of(options)
    thrust_u, _ = first_guess(upper, environment, layout(upper, options.vortex_panels), climb)
    thrust_l = thrust_u
    gamma = None
    conv = [climb / (upper.omega * upper.radius), climb / (lower.omega * lower.radius)]
    hover_u = math.sqrt(max(thrust_coefficient(layout(upper, 2), environment, thrust_u), 1e-8) / 2.0)
    lam_u, lam_l = conv  # the climb ratios (the contraction's scale)
    accel: Anderson | None = None
    history: dict[str, list[float]] = {
        k: [] for k in ("r_c_R", "U_uzadd_m_s", "upper_thrust_N", "lower_thrust_N", "upper_torque_Nm",
                        "lower_torque_Nm", "upper_collective_deg", "lower_collective_deg", "upper_rpm", "lower_rpm")}
    jac = None
    solved = None  # the last pass's circulations: the warm start of the next
    for it in range(1, options.max_iterations + 1):
        bu, bl = layout(upper, options.vortex_panels), layout(lower, options.vortex_panels)
        gu = gamma[:bu.r.size] if gamma is not None else np.zeros(bu.r.size)
        gl = gamma[bu.r.size:] if gamma is not None else np.zeros(bl.r.size)
        shape_u = shape_of(upper, environment, bu, thrust_u, gu, conv[0], numerics.far_wake_descent, free_axial=lam_u)
        shape_l = shape_of(lower, environment, bl, thrust_l, gl, conv[1], numerics.far_wake_descent, free_axial=lam_l)
        psi_l = -index if index is not None else 0.0
        wake_u = make_wake(upper, environment, bu, shape_u, gu, 0.0, 0.0, numerics)
        wake_l = make_wake(lower, environment, bl, shape_l, gl, options.spacing, psi_l, numerics)
        su, sl = upper.rotation_sign, lower.rotation_sign
        at_l = [psi_l] if steady else phase_azimuths(0.0, upper.blade.blades, numerics.phases)
        at_u = [0.0] if steady else phase_azimuths(0.0, lower.blade.blades, numerics.phases)
        infl = {(0, 0): influence_on(wake_u, bu, su, 0.0, [0.0]),
                (1, 1): influence_on(wake_l, bl, sl, options.spacing, [psi_l])}
        if options.coupling:
            infl[(1, 0)] = influence_on(wake_u, bl, sl, options.spacing, at_l, CROSS_SUBPOINTS)
            infl[(0, 1)] = influence_on(wake_l, bu, su, 0.0, at_u)  # the lower wake stays below the upper disk
        upper, lower, solved, els, jac = _trimmed(trim, upper, lower, options, environment, climb, infl, solved, jac)
        bu, bl = layout(upper, options.vortex_panels), layout(lower, options.vortex_panels)
        (Tu, Qu), (Tl, Ql) = totals(bu, els[0]), totals(bl, els[1])
        n_u = bu.r.size
        cross_u = _disk_mean(bu, infl[(0, 1)][0] @ solved[n_u:]) if options.coupling else 0.0
        cross_l = _disk_mean(bl, infl[(1, 0)][0] @ solved[:n_u]) if options.coupling else 0.0
        conv_new = [(climb + cross_u) / (upper.omega * upper.radius), (climb + cross_l) / (lower.omega * lower.radius)]
        shape_now = shape_of(upper, environment, bu, Tu, solved[:n_u], conv_new[0], free_axial=lam_u)
        cross = crossing(shape_now, upper.radius, options.spacing)
        _record(history, cross[0], cross_u, Tu, Tl, Qu, Ql, upper, lower)
        # the wake's parameters: thrusts, convection ratios and the circulations its shape is built from
        p_new = np.r_[Tu, Tl, conv_new, solved]
        if gamma is None:  # the first pass's wake had no circulation to shape it: start the iteration from here
            thrust_u, thrust_l, conv, gamma = Tu, Tl, list(conv_new), solved.copy()
            continue
        p = np.r_[thrust_u, thrust_l, conv, gamma]
        hover = math.sqrt(max(thrust_coefficient(bu, environment, Tu + Tl), 1e-8) / 2.0)
        g_size = float(np.max(np.abs(solved))) or 1.0
        size = np.r_[abs(Tu), abs(Tl), hover, hover, np.full(solved.size, g_size)]
        if np.all(np.abs(p_new - p) <= size * max(options.tolerance, GEOMETRY_TOLERANCE)):
            return _solution(upper, lower, options, environment, bu, bl, els, solved, infl, climb, cross,
                             conv_new, index, it, history, Tu, Tl, Qu, Ql)
        if accel is None:
            accel = Anderson(np.r_[abs(Tu), abs(Tl), hover_u, hover_u, np.full(solved.size, g_size)])
        x = accel.step(p, p_new)
        thrust_u, thrust_l, conv, gamma = x[0], x[1], list(x[2:4]), x[4:]
    raise ConvergenceError(f"vortex wake: the coaxial wake geometry did not settle in {options.max_iterations} passes "
                           f"(thrusts {history['upper_thrust_N'][-1]:.6g} / {history['lower_thrust_N'][-1]:.6g} N)")


def _disk_mean(blade, uz) -> float:
    """Area-weighted mean over the bladed disk [m/s]: sum(u r dr) / sum(r dr)."""
    w = blade.r * blade.dr
    return float(uz @ w / w.sum())


def _solve_at(upper, lower, o, env, climb, infl, gamma):
    bu, bl = layout(upper, o.vortex_panels), layout(lower, o.vortex_panels)
    base = [(np.full(b.r.size, climb), b.rotor.omega * b.r) for b in (bu, bl)]
    gamma, els = solve_circulation([bu, bl], env, base, infl, gamma)

    class _Loads:  # what _Trim.residuals and scale read
        def __init__(self, b, el):
            self.thrust, self.torque = totals(b, el)

    return gamma, els, _Loads(bu, els[0]), _Loads(bl, els[1])


def _trimmed(trim, upper, lower, o, env, climb, infl, gamma, jac, solve_at=None):
    """The circulations and the trim in frozen wakes: Newton on the trim variables with forward-difference
    sensitivities (the first time; Broyden's updates after), each step limited as the momentum model's trim.
    solve_at: the frozen-wake solve (this module's _solve_at, climb the axial speed; skewed_pair's in
    oblique flow, climb its flow)."""
    _solve_at_ = solve_at or _solve_at
    gamma, els, lu, ll = _solve_at_(upper, lower, o, env, climb, infl, gamma)
    if not trim.active:
        return upper, lower, gamma, els, jac
    for _ in range(TRIM_ITERATIONS):
        g = trim.residuals(lu, ll)
        scale = trim.scale(lu, ll)
        if np.all(np.abs(g) <= TRIM_TOLERANCE * scale):
            return upper, lower, gamma, els, jac
        x = trim.values(upper, lower)
        if jac is None:
            jac = np.zeros((g.size, x.size))
            for k in range(x.size):
                h = np.zeros(x.size)
                h[k] = 1e-3 * x[k] if trim.by_rpm else math.radians(0.05)
                up2, lo2 = trim.apply(upper, lower, x + h)
                _, _, a, b = _solve_at_(up2, lo2, o, env, climb, infl, gamma)
                jac[:, k] = (trim.residuals(a, b) - g) / h[k]
            if o.thrust is not None and o.trim != "torque":
                jac[1] = [1.0, -1.0]  # both collectives (rpms) move together: their difference is kept
        try:
            dx = -np.linalg.solve(jac, g)
        except np.linalg.LinAlgError:
            raise ConvergenceError("vortex wake: singular trim sensitivities") from None
        x_new = trim.bounded(trim.limited(x, dx))
        if np.any(trim.bounded(trim.limited(x, dx)) != trim.limited(x, dx)):
            trim.stuck += 1
            if trim.stuck >= 8:
                raise trim.limit_error(trim.limited(x, dx), lu, ll)
        upper, lower = trim.apply(upper, lower, x_new)
        gamma, els, lu, ll = _solve_at_(upper, lower, o, env, climb, infl, gamma)
        g_new = trim.residuals(lu, ll)
        step = x_new - x
        if np.dot(step, step) > 0.0:
            jac = jac + np.outer(g_new - g - jac @ step, step) / np.dot(step, step)
    raise trim.no_progress_error() if trim.best[1] is not None else ConvergenceError(
        f"vortex wake: the trim did not converge in {TRIM_ITERATIONS} steps in frozen wakes")


def _record(h, r_c, cross_u, Tu, Tl, Qu, Ql, upper, lower):
    h["r_c_R"].append(r_c)
    h["U_uzadd_m_s"].append(cross_u)
    h["upper_thrust_N"].append(Tu), h["lower_thrust_N"].append(Tl)
    h["upper_torque_Nm"].append(Qu), h["lower_torque_Nm"].append(Ql)
    h["upper_collective_deg"].append(math.degrees(upper.collective))
    h["lower_collective_deg"].append(math.degrees(lower.collective))
    h["upper_rpm"].append(upper.rpm), h["lower_rpm"].append(lower.rpm)


def _solution(upper, lower, o, env, bu, bl, els, gamma, infl, climb, cross, conv, index, it, history, Tu, Tl, Qu, Ql):
    n_u = bu.r.size
    gu, gl = gamma[:n_u], gamma[n_u:]
    # the arriving flow without the rotor's own wake: freestream, rotation and the other wake
    zero = np.zeros((3, 1, 1))
    cu, cl = infl.get((0, 1), zero), infl.get((1, 0), zero)
    arr_u = (climb + (cu[0] @ gl if o.coupling else 0.0), upper.omega * bu.r + (cu[1] @ gl if o.coupling else 0.0))
    arr_l = (climb + (cl[0] @ gu if o.coupling else 0.0), lower.omega * bl.r + (cl[1] @ gu if o.coupling else 0.0))
    free = np.array([0.0, 0.0, climb])
    s_u = rotor_solution(upper, env, bu, els[0], arr_u, Tu, Qu, free)
    s_l = rotor_solution(lower, env, bl, els[1], arr_l, Tl, Ql, free)
    CT_u = thrust_coefficient(bu, env, Tu)
    lam = climb / (upper.omega * upper.radius)
    psi_land = crossing(shape_of(upper, env, bu, Tu, gu, lam, free_axial=lam), upper.radius,
                        o.spacing)[1]
    own_l = _disk_mean(bl, infl[(1, 1)][0] @ gl)
    return VortexCoaxialSolution(upper=s_u, lower=s_l, options=o, contraction=Contraction(cross[0], cross[1]),
                                 wake_offset=np.zeros(2), lower_mean_induced=own_l, iterations=it, history=history,
                                 landgrebe_r_c_R=float(tip_contraction(CT_u, psi_land)), convection=tuple(conv),
                                 index_angle=index, gamma={"upper": gu, "lower": gl, "upper_r_m": bu.r,
                                                           "lower_r_m": bl.r})
