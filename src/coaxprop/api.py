"""The Python entry point of CONTRACT.md: solve_case(path or dict) -> the JSON result as a dict."""
from __future__ import annotations

import math
import os
from dataclasses import replace

import numpy as np

from .cases import Case, load_case
from .errors import CaseError
from .flow import Environment, FlightState, element_inflow
from .coaxial import CoaxialOptions, CoaxialSolution, solve_coaxial
from .compressibility import MACH_LIMIT
from .results import case_result, check_finite
from .rotor import Rotor
from .solver import azimuths, solve
from .validity import (MACH_REFUSE, MACH_WARNING, TURBULENT_WAKE_WARNING, VORTEX_RING_DESCENT,  # noqa: F401
                       VORTEX_RING_IN_PLANE, supersonic_error, validity_warnings)

def arriving_tip_mach(rotor: Rotor, state: FlightState, environment: Environment, hub_velocity=None, rpm=None):
    """The largest Mach number of the air arriving at the blade tip, before any induction:
    |(U_z, Omega R + U_theta)| / a over a revolution (freestream, wind, gusts, body rates).
    For many operating points at once (solver.solve_batch): hub_velocity (n, 3), their uniform
    freestreams in rotor axes, and rpm (n,) [1/min] give an array (n,)."""
    psi = azimuths(36)
    uz, uth, _ = element_inflow(state, rotor.mount, rotor.rotation_sign, np.array([rotor.radius]), psi,
                                hub_velocity=hub_velocity)
    if hub_velocity is None:
        return float(np.hypot(uz, rotor.omega * rotor.radius + uth).max() / environment.speed_of_sound)
    tip = (np.asarray(rpm, dtype=float) * (np.pi / 30.0) * rotor.radius)[:, None, None]
    return np.hypot(uz, tip + uth).max(axis=(-2, -1)) / environment.speed_of_sound


def refuse_supersonic_tips(rotor: Rotor, state: FlightState, environment: Environment) -> None:
    """CaseError naming rotor.NAME.rpm where the arriving flow at the tip is supersonic."""
    m = arriving_tip_mach(rotor, state, environment)
    if m > MACH_REFUSE:
        raise supersonic_error(rotor.name, rotor.rpm, m, "the tip speed with the flight speed", environment)


def coaxial_options(case: Case, upper: Rotor) -> CoaxialOptions:
    """The case's coaxial options, with a required total_CT turned into newtons (one disk, the
    upper rotor's area and tip speed)."""
    c = case.coaxial
    if c.total_CT is None:
        return c.options
    R, omega = upper.radius, upper.omega
    thrust = c.total_CT * case.environment.density * math.pi * R**2 * (omega * R) ** 2
    return replace(c.options, thrust=thrust, thrust_key="total_CT")


def solve_case_objects(case: Case):
    """Solve every rotor of a parsed case: the coaxial pair coupled, the others alone.

    Returns (solutions in the case's rotor order, the CoaxialSolution or None, warnings)."""
    by_name = {r.name: r for r in case.rotors}
    for r in case.rotors:  # refuse supersonic tips before spending a solve on them
        refuse_supersonic_tips(r, case.flight, case.environment)
    coax = None
    solved = {}
    if case.coaxial is not None:
        up, low = by_name[case.coaxial.upper], by_name[case.coaxial.lower]
        coax = solve_coaxial(up, low, coaxial_options(case, up), case.flight, case.environment)
        solved[up.name], solved[low.name] = coax.upper, coax.lower
    for r in case.rotors:
        if r.name not in solved:
            solved[r.name] = solve(r, case.flight, case.environment)
    solutions = [solved[r.name] for r in case.rotors]
    warnings = [w for s in solutions for w in validity_warnings(s)]
    if coax is not None:
        warnings += coaxial_warnings(coax)
    return solutions, coax, warnings


COAXIAL_SPACING_R = (0.1, 1.0)  # spacings [R] the coupling was built for (module text of coaxial_warnings)
WAKE_AGE_MAX = 4.0 * math.pi  # wake ages Landgrebe's prescribed wake was fitted over (two revolutions)


def coaxial_warnings(c: CoaxialSolution) -> list[str]:
    """Where the coaxial coupling is stretched.

    Spacing: Landgrebe's prescribed hover wake was fitted to tip-vortex positions over about two
    revolutions of wake age, and the coaxial data it is compared with (Harrington 0.16-0.19 R,
    Dingeldein 0.16 R, later model rotors up to about 0.5 R) lie inside 0.1-1.0 R. Closer than 0.1 R
    the lower blades cut through the upper blades' near wake, an unsteady blade-vortex interaction
    the steady mapping of the contracted slipstream leaves out; farther than 1 R or beyond two
    revolutions r_c is extrapolated."""
    out = []
    R = c.upper.rotor.radius
    h = c.options.spacing / R
    psi_w = c.contraction.psi_w
    lo, hi = COAXIAL_SPACING_R
    if h > hi or psi_w > WAKE_AGE_MAX:
        out.append(f"coaxial spacing {h:.3g} R (wake age {math.degrees(psi_w):.0f} deg) exceeds the range "
                   f"Landgrebe's hover wake was fitted for (spacing up to {hi:g} R, wake ages up to about two "
                   f"revolutions); r_c is extrapolated")
    if h < lo:
        out.append(f"coaxial spacing {h:.3g} R is below the range the wake model was built for ({lo:g}-{hi:g} R): "
                   f"the lower blades cut the upper rotor's near wake, an unsteady interaction the steady "
                   f"slipstream mapping leaves out")
    if np.any(c.wake_offset):
        out.append("oblique flight: the upper wake is skewed rigidly by the in-plane flow (docs/coaxial.md); "
                   "no double section at its edge")
    return out


def solve_case(case: str | os.PathLike | dict) -> dict:
    """Solve a case file (path) or a dict with the case file's structure.

    Returns a dict with the content of `coaxprop solve --json` (CONTRACT.md). Raises CaseError
    for bad input and ConvergenceError when the solution does not converge.
    """
    parsed = load_case(case)
    if parsed.wing is not None:  # a propeller behind a wing tip (wingtip.py)
        from .wingtip_result import solve_wingtip_case

        result = solve_wingtip_case(parsed)
    else:
        solutions, coax, warnings = solve_case_objects(parsed)
        result = case_result(solutions, warnings, coax)
    check_finite(result)
    return result
