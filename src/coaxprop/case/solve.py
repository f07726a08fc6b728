"""The one case dispatcher: a parsed case solved, every rotor alone, the coaxial pair coupled and
trimmed, the wingtip propeller in the wing's tip vortex, with every refusal and validity warning.

`solve_parsed` solves one operating point (api.solve_case, `coaxprop solve`, the per-point sweep,
demo, the validation scripts); `solve_parsed_batch` solves many operating points of a case without
a coaxial pair or a wing at once (the batched sweep), giving each point what `solve_parsed` gives
it: the same numbers to the last bit, the same warnings and the same refusal, in the same order.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import cast

import numpy as np

from coaxprop.case.parse import Case
from coaxprop.core.inflow import freestream_in_rotor_axes
from coaxprop.core.rotor import Rotor
from coaxprop.core.solver import BatchSolution, RotorSolution, solve, solve_batch
from coaxprop.core.trim import TrimResult, trim_rotor
from coaxprop.core.validity import (
    MACH_REFUSE,
    arriving_tip_mach,
    may_warn,
    point_state,
    refuse_supersonic_tips,
    rotor_warnings,
    supersonic_error,
    validity_warnings,
)
from coaxprop.coupling.coaxial.iteration import solve_coaxial
from coaxprop.coupling.coaxial.metrics import coaxial_warnings
from coaxprop.coupling.coaxial.options import CoaxialOptions, CoaxialSolution
from coaxprop.coupling.wingtip.coupling import (
    WingtipSetup,
    WingtipSolution,
    equal_thrust,
    solve_wingtip,
)
from coaxprop.errors import CaseError, ConvergenceError


@dataclass(frozen=True)
class CaseSolution:
    """A case solved at its operating point.

    rotors: the RotorSolution of every rotor in the case's order (the coaxial pair as coupled, the
    wingtip propeller in the tip vortex); coaxial: the CoaxialSolution or None; wingtip: the
    WingtipSolution (wing, vortex, propeller with and without it) or None; equal_thrust: the
    wingtip equal-thrust comparison (coupling/wingtip/coupling.py: equal_thrust) or None;
    warnings: where the model is stretched, in the case's rotor order, then the pair's or wing's;
    trims: {rotor name: TrimResult} of the rotors trimmed by their own `trim` (core/trim.py);
    vortex: {rotor name: (VortexInduction, the vortex-wake solution of coupling/vortex/rotor.py or
    skewed.py)} of the rotors solved alone in their prescribed vortex wake (case/induction.py).
    """

    rotors: tuple[RotorSolution, ...]
    coaxial: CoaxialSolution | None = None
    wingtip: WingtipSolution | None = None
    equal_thrust: dict | None = None
    warnings: tuple[str, ...] = ()
    trims: dict[str, TrimResult] | None = None
    vortex: dict | None = None


def coaxial_options(case: Case, upper: Rotor) -> CoaxialOptions:
    """The case's coaxial options, with a required total_CT turned into newtons (one disk, the
    upper rotor's area and tip speed)."""
    c = case.coaxial
    assert c is not None, "a case with a [coaxial] table"
    if c.total_CT is None:
        return c.options
    R, omega = upper.radius, upper.omega
    thrust = c.total_CT * case.environment.density * math.pi * R**2 * (omega * R) ** 2
    return replace(c.options, thrust=thrust, thrust_key="total_CT")


def solve_parsed(case: Case) -> CaseSolution:
    """Solve a parsed case: refuse supersonic tips, solve the coaxial pair coupled, the wingtip
    propeller in the tip vortex (with the equal-thrust comparison) and every other rotor alone,
    then word the validity warnings.

    Raises CaseError for a refused case (naming the key) and ConvergenceError where a solution
    does not converge.
    """
    targets = dict(case.trims)
    for r in case.rotors:  # refuse supersonic tips before spending a solve on them (a trim by rpm sets the rpm)
        if r.name not in targets or targets[r.name].by != "rpm":
            refuse_supersonic_tips(r, case.flight, case.environment)
    trims: dict[str, TrimResult] = {}
    solved: dict[str, RotorSolution] = {}
    coax = ws = None
    if case.coaxial is not None:
        by_name = {r.name: r for r in case.rotors}
        up, low = by_name[case.coaxial.upper], by_name[case.coaxial.lower]
        options = coaxial_options(case, up)
        if options.interference == "vortex_wake" and options.wake == "free":  # imported here: Numba, as below
            from coaxprop.coupling.vortex.free_coaxial import solve_free_coaxial

            pair: CoaxialSolution = solve_free_coaxial(up, low, options, case.flight, case.environment)
        elif options.interference == "vortex_wake":  # imported here: its Biot-Savart kernel loads Numba
            from coaxprop.coupling.vortex.coupling import solve_vortex_coaxial
            from coaxprop.coupling.vortex.skewed_pair import solve_skewed_vortex_coaxial

            oblique = in_plane_speed(up, case.flight) > 1e-9 * up.omega * up.radius
            pair = (solve_skewed_vortex_coaxial if oblique else solve_vortex_coaxial)(
                up, low, options, case.flight, case.environment)
        else:
            pair = solve_coaxial(up, low, options, case.flight, case.environment)
        solved[up.name], solved[low.name] = pair.upper, pair.lower
        coax = pair
    wing = cast("WingtipSetup | None", case.wing)  # Case.wing: the WingtipSetup of a [wing] table, or None
    in_wake = dict(case.vortex)
    vortex: dict = {}
    for r in case.rotors:
        if r.name in solved:
            continue
        if r.name in in_wake:  # the rotor alone in its prescribed vortex wake (refusals: case/induction.py)
            vortex[r.name] = (in_wake[r.name], solve_in_vortex_wake(r, in_wake[r.name], case.flight, case.environment))
            solved[r.name] = vortex[r.name][1].solution
            continue
        if wing is not None and r.name == wing.propeller:
            ws = solve_wingtip(r, wing, case.flight, case.environment)
            solved[r.name] = ws.with_vortex
        elif r.name in targets:  # the rotor's own trim (core/trim.py), on the one solve path
            trims[r.name] = trim_rotor(r, targets[r.name], case.flight, case.environment)
            solved[r.name] = trims[r.name].solution
        else:
            solved[r.name] = solve(r, case.flight, case.environment)
    same_thrust, said = equal_thrust_comparison(case, ws) if ws is not None else (None, [])
    solutions = tuple(solved[r.name] for r in case.rotors)
    warnings = [w for s in solutions for w in validity_warnings(s)]
    if coax is not None:
        warnings += coaxial_warnings(coax)
    if ws is not None:
        warnings += wing_warnings(ws) + said
    warnings += [vortex_rotor_warning(name) for name in vortex]
    return CaseSolution(solutions, coax, ws, same_thrust, tuple(warnings), trims or None, vortex or None)


def solve_in_vortex_wake(rotor: Rotor, induction, state, environment):
    """The rotor alone in its prescribed vortex wake (docs/vortex-wake.md): the steady wake in hover
    and axial flight (coupling/vortex/rotor.py), the skewed wake at the induction's blade positions
    per passage where the flow has an in-plane part (coupling/vortex/skewed.py). Imported here: the
    Biot-Savart kernel loads Numba."""
    from coaxprop.coupling.vortex.rotor import solve_vortex_rotor
    from coaxprop.coupling.vortex.skewed import solve_skewed_vortex_rotor
    from coaxprop.coupling.vortex.wake import WakeNumerics

    numerics = WakeNumerics(turns=induction.wake_turns, per_turn=induction.wake_segments_per_turn,
                            core_radius_c=induction.core_radius_c)
    speed = in_plane_speed(rotor, state)
    oblique = speed > 1e-9 * rotor.omega * rotor.radius
    if induction.wake == "free":
        from coaxprop.coupling.vortex.free_rotor import solve_free_rotor

        if oblique:
            raise CaseError(f"rotor.{rotor.name}.wake", "the free wake is built for hover and axial climb (got an "
                            f"in-plane speed of {speed:.3g} m/s): give wake = \"prescribed\"")
        return solve_free_rotor(rotor, state, environment, numerics, panels=induction.vortex_panels)
    if oblique:
        return solve_skewed_vortex_rotor(rotor, state, environment, numerics, panels=induction.vortex_panels,
                                         phases=induction.wake_phases)
    return solve_vortex_rotor(rotor, state, environment, numerics, panels=induction.vortex_panels)


def in_plane_speed(rotor: Rotor, state) -> float:
    """The in-plane part of the rotor's uniform freestream [m/s]: above 1e-9 of the tip speed the vortex
    wake is skewed (coupling/vortex/skewed.py, skewed_pair.py), else steady."""
    v = freestream_in_rotor_axes(state, rotor.mount)
    return math.hypot(v[0], v[1])


def vortex_rotor_warning(name: str) -> str:
    """What a rotor solved in its vortex wake is still short of (docs/vortex-wake.md)."""
    return (f"rotor {name}: the vortex wake is new: on Harrington rotor 1 in hover its induced power factor is "
            f"below the 1.1-1.2 of real rotors, so its induced power is optimistic (docs/vortex-wake.md); "
            f"compare with induction = \"momentum\"")


WING_CL_WARNING = 1.4  # section cl beyond which the (linear, attached-flow) lifting line is doubtful


def wing_warnings(ws: WingtipSolution) -> list[str]:
    """The wing's warning where its section cl leaves attached flow."""
    y, _ = ws.wing.stations(201)
    cl = float(np.max(np.abs(ws.wing.section_cl(y))))
    out = []
    if cl > WING_CL_WARNING:
        out.append(f"wing: section cl reaches {cl:.2f}; the lifting line assumes attached flow "
                   f"(linear lift), so the wing and its vortex are doubtful there")
    return out


def equal_thrust_comparison(case: Case, ws: WingtipSolution) -> tuple[dict | None, list[str]]:
    """The equal-thrust comparison (coupling/wingtip/coupling.py: rpm trimmed with and without the
    vortex to the same thrust, the shaft power saved) and its warnings. A target given as
    wing.equal_thrust_N that cannot be met is a CaseError naming it; the default target (the
    isolated propeller's thrust at its rpm) that cannot be met gives None and a warning saying why."""
    setup = ws.setup
    rotor = ws.isolated.rotor
    given = setup.equal_thrust is not None
    try:
        if not given and not ws.isolated.thrust > 0.0:
            raise ValueError(f"the isolated propeller gives no thrust ({ws.isolated.thrust:.4g} N) at "
                             f"{rotor.rpm:g} rpm: no thrust to match")
        out = equal_thrust(rotor, setup, case.flight, case.environment, thrust=setup.equal_thrust, base=ws)
        for which in ("isolated", "wingtip"):
            mach = out[f"section_mach_max_{which}"]
            if mach > MACH_REFUSE:
                raise ValueError(f"the {which} propeller needs {out['rpm_' + which]:.5g} rpm, where its "
                                 f"blade sections reach Mach {mach:.3g} (supersonic)")
    except (ConvergenceError, ValueError) as e:
        why = e.message if isinstance(e, ConvergenceError) else str(e)
        if given:
            raise CaseError("wing.equal_thrust_N", f"the equal-thrust comparison cannot be made: {why} "
                            f"(got {setup.equal_thrust:g})") from None
        return None, [f"wing: no equal-thrust comparison: {why}"]
    return out, []


@dataclass(frozen=True)
class CaseBatch:
    """Many operating points of a case solved at once.

    rotors: the BatchSolution of every rotor in the case's order; errors: for each point None, or
    the CaseError or ConvergenceError solve_parsed raises at that point (its numbers are then not
    to be used); warnings: for each point the warnings solve_parsed gives there (empty where refused).
    """

    rotors: tuple[BatchSolution, ...]
    errors: tuple
    warnings: tuple[tuple[str, ...], ...]


def solve_parsed_batch(case: Case, *, rpm: dict | None = None, collective: dict | None = None,
                       velocity=None, inflow_angle=None) -> CaseBatch:
    """Solve many operating points of a case without a coaxial pair or a wing, each rotor batched
    (core/solver.py: solve_batch).

    Parameters
    ----------
    case : the parsed case.
    rpm, collective : {rotor index: array} of rpm [1/min] and collective [rad] replacing the rotor's.
    velocity, inflow_angle : arrays [m/s], [rad] replacing the flight state's.
        All arrays broadcast to one batch shape.

    Returns
    -------
    CaseBatch: per point, the refusal solve_parsed makes there (supersonic arriving tip, a rotor
    not converged, supersonic sections, in that order and rotor by rotor) or its warnings.
    """
    if case.coaxial is not None or case.wing is not None or case.trims or case.vortex:
        raise ValueError("solve_parsed_batch: a case with a coaxial pair, a wing, a trimmed rotor or a rotor in "
                         "its vortex wake is solved point by point")
    rpm, collective = rpm or {}, collective or {}
    env, state = case.environment, case.flight
    batches = []
    for i, rotor in enumerate(case.rotors):
        over = {"rpm": rpm.get(i), "collective": collective.get(i), "velocity": velocity,
                "inflow_angle": inflow_angle}
        batches.append(solve_batch(rotor, state, env, **{k: v for k, v in over.items() if v is not None}))
    n = max(b.rpm.size for b in batches)
    errors: list = [None] * n
    for rotor, b in zip(case.rotors, batches):  # as refuse_supersonic_tips
        rpm_b = np.broadcast_to(b.rpm, (n,))
        mach = arriving_tip_mach(rotor, state, env, hub_velocity=np.broadcast_to(b.freestream, (n, 3)), rpm=rpm_b)
        for j in np.flatnonzero(mach > MACH_REFUSE):
            if errors[j] is None:
                errors[j] = supersonic_error(rotor.name, float(rpm_b[j]), float(mach[j]),
                                             "the tip speed with the flight speed", env)
    for b in batches:  # as solve
        failure = np.broadcast_to(np.asarray(b.failure, dtype=object), (n,))
        for j in np.flatnonzero(~np.broadcast_to(b.converged, (n,))):
            if errors[j] is None:
                errors[j] = ConvergenceError(failure[j])
    warnings: list[list[str]] = [[] for _ in range(n)]
    for rotor, b in zip(case.rotors, batches):  # as validity_warnings, which refuses supersonic sections
        st = {k: np.broadcast_to(v, (n,) + np.shape(v)[1:]) for k, v in b.states.items()}
        fire = may_warn(rotor, env, st) | (st["mach_max"] > MACH_REFUSE)
        rpm_b = np.broadcast_to(b.rpm, (n,))
        for j in np.flatnonzero(fire):
            if errors[j] is not None:
                continue
            try:
                warnings[j] += rotor_warnings(rotor.replace(rpm=float(rpm_b[j])), env, point_state(st, j))
            except CaseError as e:
                errors[j] = e
    return CaseBatch(tuple(batches), tuple(errors),
                     tuple(() if e is not None else tuple(w) for e, w in zip(errors, warnings)))
