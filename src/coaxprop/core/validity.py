"""Where the model is stretched or does not apply, at one operating point of one rotor: the
validity warnings solve reports (turbulent-wake and vortex-ring states, section Mach and Reynolds
numbers outside what the polar knows) and the refusal of supersonic sections.

The same rules serve one solved rotor (validity_warnings) and every point of a batched sweep
(point_states reduces the elements of many points at once; rotor_warnings words one point)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from coaxprop.core.inflow import Environment, FlightState, azimuths, element_inflow, freestream_in_rotor_axes
from coaxprop.core.rotor import Rotor
from coaxprop.errors import CaseError

TURBULENT_WAKE_WARNING = 0.05  # share of elements in the empirical band that earns a warning


MACH_WARNING = 0.6  # section Mach number above which the analytic polar (no compressibility) is doubtful:
                   # Prandtl-Glauert's 1 / sqrt(1 - M^2) is 1.25 there, a quarter more lift slope


MACH_REFUSE = 1.0  # section Mach number above which a blade section is supersonic: refused


VORTEX_RING_DESCENT = (0.25, 2.0)  # axial descent rates, in hover induced velocities v_h, of the vortex-ring


                                  # state (Johnson, Helicopter Theory, sec. 4.2; Wolkovitch 1972)
VORTEX_RING_IN_PLANE = 1.0  # in-plane speed [v_h] above which the ring is blown away (Wolkovitch's boundary)


def supersonic_error(name: str, rpm: float, mach: float, what: str, environment) -> CaseError:
    """The refusal of a rotor whose blade sections (or arriving tip flow, `what`) reach Mach `mach`."""
    return CaseError(f"rotor.{name}.rpm", f"{what} reaches Mach {mach:.3g} (speed of sound "
                     f"{environment.speed_of_sound:g} m/s): supersonic blade sections, where blade element "
                     f"theory with an incompressible polar does not apply (limit Mach {MACH_REFUSE:g}); "
                     f"lower the rpm or the airspeed (got {rpm:g})")


def _polar_range(polar, name: str):
    """A polar's declared validity range (reynolds_range or mach_range: (low, high) or a callable
    returning it), or None where it declares none (the analytic polar: no Reynolds or Mach data)."""
    rng = getattr(polar, name, None)
    if callable(rng):
        rng = rng()
    if rng is None:
        return None
    lo, hi = (float(x) for x in rng)
    return lo, hi


def mach_warning_limit(polar) -> float:
    """The section Mach number above which a polar is extrapolated: the top of its Mach range, or
    MACH_WARNING for a polar that declares none (the analytic polar has no compressibility)."""
    rng = _polar_range(polar, "mach_range")
    return MACH_WARNING if rng is None else rng[1]


def vortex_ring_warning(name: str, thrust: float, freestream, radius: float, density: float) -> str | None:
    """The rotor descends along its axis at 0.25-2 hover induced velocities v_h = sqrt(T / (2 rho A))
    with little in-plane flow: the vortex-ring state, whose unsteady recirculating wake no steady
    momentum model represents (the band elements use Buhl's empirical curve). freestream: the
    uniform freestream in rotor axes [m/s], thrust [N], radius [m], density [kg/m^3]."""
    if not thrust > 0.0:
        return None
    v_h = math.sqrt(thrust / (2.0 * density * np.pi * radius ** 2))
    descent = -float(freestream[2]) / v_h
    in_plane = float(np.hypot(freestream[0], freestream[1])) / v_h
    lo, hi = VORTEX_RING_DESCENT
    if lo <= descent <= hi and in_plane < VORTEX_RING_IN_PLANE:
        return (f"rotor {name}: axial descent at {descent:.2f} v_h (v_h = {v_h:.3g} m/s, in-plane "
                f"{in_plane:.2f} v_h) is the vortex-ring state: the wake recirculates and the real thrust "
                f"fluctuates; the steady result here is an empirical mean (Buhl), outside the model's validity")
    return None


@dataclass
class PointState:
    """What the validity warnings of one rotor at one operating point look at: thrust [N], the
    uniform freestream in rotor axes [m/s], the share of elements in the turbulent-wake band, the
    largest section Mach number, and the section Reynolds numbers' range with the share of
    elements outside the polar's Reynolds data (0 where the polar declares none)."""

    thrust: float
    freestream: tuple
    turbulent_share: float
    mach_max: float
    reynolds_min: float
    reynolds_max: float
    reynolds_outside: float


def rotor_warnings(rotor, environment, p: PointState) -> list[str]:
    """Where the model is stretched at one operating point, said plainly; where it does not apply
    at all (supersonic sections), CaseError naming rotor.NAME.rpm."""
    out = []
    name = rotor.name
    if p.turbulent_share > TURBULENT_WAKE_WARNING:
        out.append(f"rotor {name}: {100 * p.turbulent_share:.0f} % of the blade elements are in the turbulent-wake "
                   f"or vortex-ring state, where momentum theory fails; their loads come from Buhl's "
                   f"empirical curve and are outside the model's validity")
    ring = vortex_ring_warning(name, p.thrust, p.freestream, rotor.radius, environment.density)
    if ring:
        out.append(ring)
    mach = p.mach_max
    if mach > MACH_REFUSE:
        raise supersonic_error(name, rotor.rpm, mach, "the blade sections' resultant speed", environment)
    if mach > mach_warning_limit(rotor.polar):
        if _polar_range(rotor.polar, "mach_range") is not None:
            out.append(f"rotor {name}: section Mach number reaches {mach:.2f}, above the polar's range "
                       f"(up to {mach_warning_limit(rotor.polar):.3g})")
        else:
            pg = 100.0 * (1.0 / math.sqrt(1.0 - min(mach, 0.99) ** 2) - 1.0)
            out.append(f"rotor {name}: section Mach number reaches {mach:.2f}; the analytic polar has "
                       f"no compressibility correction (Prandtl-Glauert would raise its lift slope by "
                       f"{pg:.0f} % there; trusted to Mach {MACH_WARNING:g}): give a polar with Mach data, "
                       f"or lower the tip speed")
    re_range = _polar_range(rotor.polar, "reynolds_range")
    if re_range is not None and p.reynolds_outside > 0.0:
        lo, hi = re_range
        out.append(f"rotor {name}: section Reynolds numbers {p.reynolds_min:.3g}-{p.reynolds_max:.3g} "
                   f"leave the polar's data ({lo:.3g}-{hi:.3g}) at {100 * p.reynolds_outside:.0f} % "
                   f"of the blade elements; the polar is extrapolated there")
    return out


def point_states(polar, thrust, freestream, elements, axes=(-2, -1)) -> dict:
    """The PointState fields of one point or of a batch of points (reduced over `axes`, the
    azimuth and radius axes of `elements`), as arrays."""
    re = np.asarray(elements.reynolds)
    re_range = _polar_range(polar, "reynolds_range")
    if re_range is None:
        outside = np.zeros(np.shape(thrust))
    else:
        outside = ((re < re_range[0]) | (re > re_range[1])).mean(axis=axes)
    # the arrays' own reductions: what np.mean, np.max and np.min call, without their wrappers
    band = np.asarray(elements.turbulent_wake)  # its mean: the count over the size (np.mean's exact sum)
    n = band.size if axes is None else math.prod(band.shape[a] for a in axes)
    return dict(thrust=thrust, freestream=freestream,
                turbulent_share=np.count_nonzero(band, axis=axes) / n,
                mach_max=np.asarray(elements.mach).max(axis=axes), reynolds_min=re.min(axis=axes),
                reynolds_max=re.max(axis=axes), reynolds_outside=outside)


def point_state(states: dict, j: int | np.integer | tuple = ()) -> PointState:
    """The PointState of point j of point_states' arrays (j = (): the arrays of one point)."""
    one = type(j) is tuple and not j  # the arrays of one point
    fields: dict[str, Any] = {k: (tuple(np.asarray(v, dtype=float)[j].tolist()) if k == "freestream"
                                  else float(v if one else np.asarray(v)[j]))
                              for k, v in states.items()}
    return PointState(**fields)


def may_warn(rotor, environment, states: dict) -> np.ndarray:
    """Per point of point_states' arrays, whether a rule of rotor_warnings can fire there: the same
    thresholds, vectorised, so that a batch words only those points (supersonic ones included)."""
    v0 = np.asarray(states["freestream"], dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        v_h = np.sqrt(states["thrust"] / (2.0 * environment.density * np.pi * rotor.radius ** 2))
        descent = -v0[..., 2] / v_h
    lo, hi = VORTEX_RING_DESCENT
    return ((states["turbulent_share"] > TURBULENT_WAKE_WARNING) | (states["reynolds_outside"] > 0.0)
            | (states["mach_max"] > mach_warning_limit(rotor.polar)) | ((descent >= lo) & (descent <= hi)))


def validity_warnings(s) -> list[str]:
    """rotor_warnings of a solved rotor."""
    f = point_states(s.rotor.polar, s.thrust, np.asarray(s.freestream, dtype=float), s.elements, axes=None)
    return rotor_warnings(s.rotor, s.environment, point_state(f))


def arriving_tip_mach(rotor: Rotor, state: FlightState, environment: Environment, hub_velocity=None, rpm=None):
    """The largest Mach number of the air arriving at the blade tip, before any induction:
    |(U_z, Omega R + U_theta)| / a over a revolution (freestream, wind, gusts, body rates); where
    the freestream has no in-plane part and there are no body rates, hypot(U_z, Omega R) / a.
    For many operating points at once (core/solver.py: solve_batch): hub_velocity (n, 3), their uniform
    freestreams in rotor axes, and rpm (n,) [1/min] give an array (n,)."""
    if hub_velocity is None and not np.asarray(state.body_rates).any():
        v0 = freestream_in_rotor_axes(state, rotor.mount)
        if v0[0] == 0.0 and v0[1] == 0.0:  # the same arriving flow at every azimuth, U_theta = 0 exactly
            return float(np.hypot(v0[2], rotor.omega * rotor.radius) / environment.speed_of_sound)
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
