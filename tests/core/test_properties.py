"""Property-based tests (hypothesis) over random valid rotors and flight states (issue 7.1).

Rotors: 1-8 blades, radius 0.05-5 m, hub 0-0.3 R, chord and twist tables of 2-20 sections,
analytic polars with random but valid parameters. States: speed 0-60 m/s at any inflow angle
0-180 deg, rpm 500-30,000 with the tip speed capped at 250 m/s (Mach 0.73: the analytic polar
has no compressibility; supersonic tips are refused, tests/core/test_validity.py), collective
-20..45 deg, sometimes body rates.

Claims:
- every case is either a converged result with finite values everywhere, or an explicit error
  (CaseError, ConvergenceError): never NaN, never another exception;
- where momentum theory gives a bound it holds: in hover P >= T^1.5 / sqrt(2 rho A) (FM <= 1) for
  positive thrust; in axial climb with T, P > 0 the propulsive efficiency is at most Froude's
  ideal 2 / (1 + sqrt(1 + T / (q A))), q = rho V^2 / 2;
- energy: at every element the blade gives the air no less power than zero (induced and profile
  losses are not negative), so in axial flow the shaft power is at least the thrust times the axial
  speed, P >= T U_z (climb, hover, descent and windmilling alike); in oblique flow, with the hub
  force H, P >= T u_z - H u_x (the work of the whole rotor force on the arriving air);
- invariants: in axial flow the azimuth count does not matter; reversing the rotation mirrors the
  solution; the thrust is continuous as the axial speed passes through zero and through the
  windmill state.

Deterministic in CI (derandomize=True, fixed example counts, no example database). A longer
search: COAXPROP_HYPOTHESIS_EXAMPLES=2000 python -m pytest tests/core/test_properties.py (docs/reliability.md).
"""
from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, event, given, note, settings
from hypothesis import strategies as st

import coaxprop
from coaxprop.case.parse import load_case
from coaxprop.core.inflow import FlightState
from coaxprop.core.solver import solve, solve_batch
from coaxprop.errors import CaseError, ConvergenceError

LONG = int(os.environ.get("COAXPROP_HYPOTHESIS_EXAMPLES", "0") or 0)
TIP_SPEED_MAX = 250.0  # [m/s]
RHO = 1.225


def examples(n: int) -> int:
    """n examples in CI; COAXPROP_HYPOTHESIS_EXAMPLES=N for a longer search."""
    return max(n, LONG) if LONG else n


def fixed(n: int):
    return settings(derandomize=True, database=None, max_examples=examples(n), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


# ----------------------------------------------------------------------------------------------
# strategies
# ----------------------------------------------------------------------------------------------

def unit(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


@st.composite
def polars(draw):
    """A valid analytic polar: stall angles 1.7-14 deg on either side of alpha0 and of zero, cd > 0
    between them."""
    cl_alpha = draw(unit(2.0, 7.0))
    alpha0 = draw(unit(-6.0, 2.0))
    a0 = math.radians(alpha0)
    cd0 = draw(unit(0.004, 0.05))
    return {"cl_alpha_per_rad": cl_alpha, "alpha0_deg": alpha0,
            "cl_max": cl_alpha * (max(-a0, 0.0) + draw(unit(0.03, 0.25))),
            "cl_min": -cl_alpha * (max(a0, 0.0) + draw(unit(0.03, 0.25))),
            "cd0": cd0, "cd1_per_rad": draw(unit(-0.5, 0.5)) * cd0, "cd2_per_rad2": draw(unit(0.0, 2.0))}


@st.composite
def rotors(draw, name="r"):
    """A [[rotor]] table of a valid random rotor (rpm set by states())."""
    n = draw(st.integers(2, 20))
    hub = draw(st.one_of(st.just(0.0), unit(0.0, 0.3)))
    r0 = max(hub + draw(unit(0.0, 0.2)), 0.02)
    r_end = draw(st.one_of(st.just(1.0), unit(0.9, 1.0)))
    steps = np.array(draw(st.lists(unit(0.1, 1.0), min_size=n - 1, max_size=n - 1)))
    r = r0 + (r_end - r0) * np.concatenate([[0.0], np.cumsum(steps) / steps.sum()])
    r[-1] = r_end
    assume(np.all(np.diff(r) > 1e-6))
    chord = draw(st.lists(unit(0.01, 0.3), min_size=n, max_size=n))
    twist = draw(st.lists(unit(-15.0, 50.0), min_size=n, max_size=n))
    return {"name": name, "blades": draw(st.integers(1, 8)), "radius_m": draw(unit(0.05, 5.0)),
            "hub_radius_m": None if hub == 0.0 else hub, "rotation": draw(st.sampled_from(["ccw", "cw"])),
            "collective_deg": draw(unit(-20.0, 45.0)),
            "sections": {"r_R": r.tolist(), "chord_R": chord, "twist_deg": twist},
            "airfoil": draw(polars())}


ANGLES = st.one_of(st.just(0.0), st.just(180.0), st.just(90.0), unit(0.0, 180.0))


@st.composite
def cases(draw, body_rates=True, angles=ANGLES, speeds=None):
    """A whole case (dict): one random rotor in a random flight state."""
    rotor = draw(rotors())
    R = rotor["radius_m"]
    hub = rotor.pop("hub_radius_m")
    if hub is not None:
        rotor["hub_radius_m"] = hub * R
    rpm = draw(unit(500.0, 30000.0))
    rotor["rpm"] = min(rpm, TIP_SPEED_MAX / R * 30.0 / math.pi)
    speed = draw(speeds if speeds is not None else st.one_of(st.just(0.0), unit(0.0, 60.0)))
    flight = {"velocity_m_s": speed, "inflow_angle_deg": draw(angles)}
    if body_rates and draw(st.integers(0, 3)) == 0:
        flight["body_rates_deg_s"] = draw(st.lists(unit(-180.0, 180.0), min_size=3, max_size=3))
    return {"flight": flight, "rotor": [rotor]}


# ----------------------------------------------------------------------------------------------
# checks
# ----------------------------------------------------------------------------------------------

def all_finite(x, path="result"):
    """Every number in a JSON-like structure is finite (None stands for 'not defined')."""
    if isinstance(x, dict):
        for k, v in x.items():
            all_finite(v, f"{path}.{k}")
    elif isinstance(x, (list, tuple)):
        for i, v in enumerate(x):
            all_finite(v, f"{path}[{i}]")
    elif isinstance(x, float):
        assert math.isfinite(x), f"{path} = {x}"


def solve_or_refuse(case):
    """The result, or None for an explicit refusal; any other exception fails the test."""
    try:
        result = coaxprop.solve_case(case)
    except (CaseError, ConvergenceError) as e:
        note(f"refused: {type(e).__name__}: {e}")
        event(f"refused: {type(e).__name__} {e.key if isinstance(e, CaseError) else station_kind(case, e)}")
        return None
    event("converged" + (" with warnings" if result["warnings"] else ""))
    return result


def station_kind(case, e: ConvergenceError) -> str:
    """'at a hub or tip station' where the first element that did not converge sits at the hub
    radius or the tip (loss factor floored; see
    test_floored_hub_station_with_negative_loading_converges), else 'elsewhere'."""
    import re

    m = re.search(r"at r = ([-0-9.e+]+) m", e.message)
    rotor = case["rotor"][0]
    ends = [rotor["radius_m"], rotor.get("hub_radius_m", -1.0)]
    if m and any(abs(float(m.group(1)) - x) <= 1e-5 * rotor["radius_m"] for x in ends):
        return "at a hub or tip station (F floored)"
    return "elsewhere"


def froude_efficiency(T, V, R):
    """Ideal propulsive efficiency of an actuator disk of radius R [m] giving thrust T [N] at V [m/s]."""
    return 2.0 / (1.0 + math.sqrt(1.0 + T / (0.5 * RHO * V * V * math.pi * R * R)))


# ----------------------------------------------------------------------------------------------
# every result is right or an explicit error
# ----------------------------------------------------------------------------------------------

@fixed(600)
@given(cases())
def test_every_case_is_a_finite_result_or_an_explicit_error(case):
    result = solve_or_refuse(case)
    if result is None:
        return
    assert result["converged"] is True
    all_finite(result)
    (r,) = result["rotors"].values()
    if case["flight"]["inflow_angle_deg"] in (0.0, 180.0) and "body_rates_deg_s" not in case["flight"]:
        # axial flow (no swirl arrives, U_t = Omega r): element by element the shaft power less the
        # thrust power is L w + D W, the induced and profile losses, neither negative; so
        # P >= T U_z with U_z the signed axial speed (descent and windmilling included)
        T, P, Uz = r["thrust_N"], r["power_W"], r["axial_speed_m_s"]
        assert Uz == pytest.approx(case["flight"]["velocity_m_s"] * (1.0 if case["flight"]["inflow_angle_deg"] == 0.0
                                                                     else -1.0), rel=1e-12, abs=1e-300)
        assert P >= T * Uz - 1e-9 * (abs(P) + abs(T * Uz)), f"P = {P:.6g} W below T U_z = {T * Uz:.6g} W"


@fixed(150)
@given(cases())
def test_no_element_takes_energy_from_the_induced_and_profile_losses(case):
    """At every element, in any flow: with L normal and D along W, the power the element's force
    does on the air arriving at it is U_t dF_t - U_z dT = L w + D W (w normal to W, docs/method.md
    section 2.1); L w = rho 4 pi r F q W w^2 >= 0 at the root and D W >= 0 for cd > 0.
    A load with the wrong sign, a torque in the wrong sense or a root off the momentum balance breaks it."""
    rotor, flight = rotor_of(case)
    try:
        s = solve(rotor, flight)
    except ConvergenceError:
        return
    el = s.elements
    dFt = el.dQ / s.blade.r  # tangential force per unit span, all blades [N/m]
    given_to_air = s.ut * dFt - s.ux * el.dT
    scale = np.abs(s.ut * dFt) + np.abs(s.ux * el.dT)
    assert np.all(given_to_air >= -1e-9 * scale - 1e-300), f"min {given_to_air.min():.3g} W/m"


@fixed(150)
@given(cases(body_rates=False), st.sampled_from(["none", "coleman", "pitt_peters"]))
def test_in_oblique_flow_the_shaft_power_covers_the_work_of_the_whole_rotor_force(case, gradient):
    """Energy of the whole rotor at any inflow angle: with the rotor's force (H, Y, -T) in rotor
    axes and the arriving air u = V (sin a, 0, cos a), the rotor does work -F . u = T u_z - H u_x on
    the air's motion, and what the shaft gives beyond it is induced and profile loss, so
    P >= T u_z - H u_x (windmilling included). T u_z / P alone (eta) may exceed 1 in oblique flow:
    the in-plane flow does work through H. A hub force of the wrong sign or size breaks it."""
    case["rotor"][0]["inflow_gradient"] = gradient
    result = solve_or_refuse(case)
    if result is None:
        return
    (r,) = result["rotors"].values()
    V, a = case["flight"]["velocity_m_s"], math.radians(case["flight"]["inflow_angle_deg"])
    ux, uz = V * math.sin(a), V * math.cos(a)
    T, P, H = r["thrust_N"], r["power_W"], r["hub"]["H_N"]
    work = T * uz - H * ux
    assert P >= work - 1e-9 * (abs(P) + abs(T * uz) + abs(H * ux)), f"P = {P:.6g} W below -F.u = {work:.6g} W"


@fixed(300)
@given(cases(body_rates=False, angles=st.just(0.0), speeds=st.just(0.0)))
def test_hover_power_is_at_least_the_ideal_induced_power(case):
    result = solve_or_refuse(case)
    if result is None:
        return
    (r,) = result["rotors"].values()
    T, P, R = r["thrust_N"], r["power_W"], r["radius_m"]
    if T > 0.0:
        ideal = T ** 1.5 / math.sqrt(2.0 * RHO * math.pi * R * R)
        # the actuator disk is the lower bound of induced power for any loading; 1e-9 for rounding
        assert P >= ideal * (1.0 - 1e-9), f"P = {P:.6g} W below the ideal {ideal:.6g} W"
        assert r["FM"] is not None and r["FM"] <= 1.0 + 1e-9


@fixed(300)
@given(cases(body_rates=False, angles=st.just(0.0), speeds=unit(0.5, 60.0)))
def test_climb_efficiency_is_at_most_froudes_ideal(case):
    result = solve_or_refuse(case)
    if result is None:
        return
    (r,) = result["rotors"].values()
    T, P, V = r["thrust_N"], r["power_W"], r["axial_speed_m_s"]
    if T > 0.0 and P > 0.0:
        ideal = froude_efficiency(T, V, r["radius_m"])
        note(f"eta = {r['eta']:.6g}, Froude {ideal:.6g}, turbulent-wake share {r['turbulent_wake_fraction']:.3g}")
        assert r["eta"] <= ideal * (1.0 + 1e-9)


# ----------------------------------------------------------------------------------------------
# invariants
# ----------------------------------------------------------------------------------------------

def rotor_of(case):
    parsed = load_case(case)
    return parsed.rotors[0], parsed.flight


@fixed(150)
@given(cases(body_rates=False, angles=st.sampled_from([0.0, 180.0])), st.integers(2, 13))
def test_azimuth_count_does_not_change_axial_results(case, n):
    rotor, flight = rotor_of(case)
    try:
        one = solve(rotor.replace(azimuths=1), flight)
    except ConvergenceError:
        return
    many = solve(rotor.replace(azimuths=n), flight)
    scale = RHO * math.pi * rotor.radius ** 2 * (rotor.omega * rotor.radius) ** 2  # CT = 1
    # every azimuth sees the same inflow: only the rounding of the mean differs
    assert many.thrust == pytest.approx(one.thrust, rel=1e-10, abs=1e-13 * scale)
    assert many.torque == pytest.approx(one.torque, rel=1e-10, abs=1e-13 * scale * rotor.radius)


@fixed(150)
@given(cases(body_rates=False))
def test_reversing_rotation_mirrors_the_solution(case):
    rotor, flight = rotor_of(case)
    other = rotor.replace(rotation="cw" if rotor.rotation == "ccw" else "ccw")
    try:
        a = solve(rotor, flight)
    except ConvergenceError:
        return
    b = solve(other, flight)
    scale = RHO * math.pi * rotor.radius ** 2 * (rotor.omega * rotor.radius) ** 2
    # the mirrored problem is the same problem: equal to rounding
    assert b.thrust == pytest.approx(a.thrust, rel=1e-10, abs=1e-13 * scale)
    assert b.torque == pytest.approx(a.torque, rel=1e-10, abs=1e-13 * scale * rotor.radius)
    f_scale, m_scale = 1e-10 * scale, 1e-10 * scale * rotor.radius
    assert b.hub_force[0] == pytest.approx(a.hub_force[0], abs=f_scale)
    assert b.hub_force[1] == pytest.approx(-a.hub_force[1], abs=f_scale)
    assert b.hub_moment[0] == pytest.approx(-a.hub_moment[0], abs=m_scale)
    assert b.hub_moment[1] == pytest.approx(a.hub_moment[1], abs=m_scale)


def axial_thrust(rotor):
    """Thrust [N] at signed axial speeds V [m/s] (negative: descent), vectorised (solve_batch);
    NaN where a point did not converge."""

    def f(V):
        return solve_batch(rotor, FlightState(), velocity=np.asarray(V, dtype=float)).thrust

    return f


def converges_in_axial_flow(rotor, V):
    """Whether every point of the axial speeds V [m/s] converges. A point that does not converge
    only because of a station at the hub or the tip (loss factor floored; see
    test_floored_hub_station_with_negative_loading_converges) is an event, not a failure here;
    any other non-convergence fails."""
    from coaxprop.core.residual import F_FLOOR

    b = solve_batch(rotor, FlightState(), velocity=np.asarray(V, dtype=float))
    if b.converged.all():
        return True
    for v in np.asarray(V)[~b.converged]:
        try:
            solve(rotor, FlightState(velocity=float(v)))
        except ConvergenceError:
            pass
        else:  # pragma: no cover - solve_batch and solve disagree
            raise AssertionError(f"solve_batch did not converge at V = {v} m/s, solve did")
    s = solve_sections_at(rotor, np.asarray(V)[~b.converged])
    floored = s.F <= F_FLOOR * (1.0 + 1e-9)
    assert np.all(floored[~s.converged]), "an element with F > 0 did not converge"
    event("not converged at a hub or tip station with the loss factor floored")
    return False


def solve_sections_at(rotor, V):
    from coaxprop.core.residual import Sections
    from coaxprop.core.sections import solve_sections

    b = rotor.blade
    return solve_sections(Sections(r=b.r, chord=b.chord, pitch=b.twist + rotor.collective,
                                   ux=np.asarray(V, dtype=float)[:, None], ut=rotor.omega * b.r[None, :],
                                   blades=b.blades, radius=b.radius, hub_radius=b.hub_radius, polar=rotor.polar,
                                   tip_loss=rotor.tip_loss, hub_loss=rotor.hub_loss))


@fixed(100)
@given(cases(body_rates=False, angles=st.just(0.0), speeds=st.just(0.0)))
def test_thrust_is_continuous_as_the_axial_speed_passes_through_zero(case):
    rotor, _ = rotor_of(case)
    f = axial_thrust(rotor)
    tip = rotor.omega * rotor.radius
    scale = RHO * math.pi * rotor.radius ** 2 * tip ** 2  # CT = 1
    if not converges_in_axial_flow(rotor, tip * np.array([0.0, 1e-4, -1e-4, 1e-7, -1e-7])):
        return
    T0 = float(f([0.0])[0])
    for d in (1e-4, 1e-7):  # in tip speeds
        Tc, Td = f([d * tip, -d * tip])
        # continuous and differentiable: the change shrinks with d (|dCT / dlambda| is of order
        # the solidity, below 10 here); 1e-10 for the root tolerance's rounding
        assert abs(Tc - T0) <= (10.0 * d + 1e-10) * scale
        assert abs(Td - T0) <= (10.0 * d + 1e-10) * scale


def jump_intervals(f, a, b, halvings):
    """largest_jump (test_symmetry.py) that also returns the final intervals: (a, b, |f(b) - f(a)|)."""
    a, b = np.array(a, dtype=float), np.array(b, dtype=float)
    fa, fb = f(a), f(b)
    for _ in range(halvings):
        m = 0.5 * (a + b)
        fm = f(m)
        left = np.abs(fm - fa) >= np.abs(fb - fm)
        b, fb = np.where(left, m, b), np.where(left, fm, fb)
        a, fa = np.where(left, a, m), np.where(left, fa, fm)
    return a, b, np.abs(fb - fa)


def coexisting_roots(rotor, v_lo, v_hi, samples=40001):
    """Whether a thrust jump between the axial speeds v_lo and v_hi [m/s] comes with an element
    whose residual has several roots over the whole range (phi0 - pi/2, phi0 + pi/2) on one side of
    the jump or both (a deeply stalled section on the post-stall polar, or cl(theta - phi0) changing
    sign there, which moves the search to the other half-bracket), so that the jump is the solver
    moving from one root to another, or a root vanishing in a fold, rather than a jump of a unique
    solution. Returns a description, or None."""
    from coaxprop.core.residual import Sections, residual

    a, b = solve(rotor, FlightState(velocity=v_lo)), solve(rotor, FlightState(velocity=v_hi))
    k = int(np.argmax(np.abs(a.elements.phi - b.elements.phi)))
    j = np.unravel_index(k, a.elements.phi.shape)
    blade, i = a.blade, j[-1]
    counts = []
    for s in (a, b):
        one = dict(r=blade.r[i], chord=blade.chord[i], pitch=blade.twist[i] + rotor.collective,
                   blades=blade.blades, radius=blade.radius, hub_radius=blade.hub_radius, polar=rotor.polar,
                   tip_loss=rotor.tip_loss, hub_loss=rotor.hub_loss)
        phi0 = math.atan2(float(s.ux[j]), float(s.ut[j]))
        x = phi0 + 0.5 * math.pi * np.linspace(-1.0 + 1e-9, 1.0 - 1e-9, samples)
        with np.errstate(over="ignore", invalid="ignore"):
            f = residual(x, Sections(ux=np.full(samples, s.ux[j]), ut=np.full(samples, s.ut[j]), **one))
        counts.append(int(np.count_nonzero(np.sign(f[:-1]) * np.sign(f[1:]) <= 0)))
    if max(counts) > 1:
        return (f"element r = {blade.r[i] / blade.radius:.3g} R: phi {float(a.elements.phi[j]):.4f} -> "
                f"{float(b.elements.phi[j]):.4f} rad, {counts[0]} and {counts[1]} roots")
    return None


@fixed(60)
@given(cases(body_rates=False, angles=st.just(0.0), speeds=st.just(0.0)))
def test_thrust_is_continuous_from_descent_through_hover_and_climb_into_windmilling(case):
    """Continuous wherever the section residuals have one root. Where an element's residual has
    several (a deeply stalled section on the post-stall polar), the root taken is the first sign
    change from phi0 on the loading's side (docs/method.md section 2.2), continuous while that root
    exists (test_thrust_is_continuous_where_a_stalled_section_has_coexisting_roots); the thrust
    jumps where it vanishes in a fold or where cl(theta - phi0) changes sign and the search moves
    to the other side (test_where_cl_vanishes_at_phi0_the_section_has_three_states_...): a switch
    between states the section can be in. Such jumps must come with coexisting roots (an event
    here); every other jump fails."""
    rotor, _ = rotor_of(case)
    tip = rotor.omega * rotor.radius
    # from a fast descent (vortex ring, turbulent wake, windmill brake) through hover and climb
    # to windmilling (V beyond the blade's pitch speed, the thrust negative)
    V = np.linspace(-0.4 * tip, 1.2 * tip, 33)
    f = axial_thrust(rotor)
    if not converges_in_axial_flow(rotor, V):
        return
    T = f(V)
    scale = max(float(np.abs(T).max()), 1e-12 * RHO * math.pi * rotor.radius ** 2 * tip ** 2)
    lo, hi, jumps = jump_intervals(f, V[:-1], V[1:], halvings=24)
    # zoomed to intervals 2^-24 of the grid step, a continuous T changes by ~1e-7 of its scale at
    # most; a jump keeps its size
    for i in np.flatnonzero(~(jumps < 1e-5 * scale)):  # NaN (a zoomed point not converged) fails too
        why = coexisting_roots(rotor, lo[i], hi[i])
        assert why is not None, f"jump of {jumps[i]:.3g} N at V = {lo[i]:.17g} m/s"
        note(f"root switch at V = {lo[i]:.9g} m/s, jump {jumps[i]:.3g} N: {why}")
        event("switch between coexisting roots (a fold, or cl(theta - phi0) changing sign)")


STALLED_ROOT = {"flight": {"velocity_m_s": 0.0}, "rotor": [{
    "name": "r", "blades": 1, "radius_m": 1.0, "rpm": 500.0,
    "sections": {"r_R": [0.02, 1.0], "chord_R": [0.25, 0.25], "twist_deg": [0.0, 0.0]},
    "airfoil": {"cl_alpha_per_rad": 2.0, "alpha0_deg": 0.0, "cl_max": 1.0, "cl_min": -1.5, "cd0": 0.03125}}]}


def test_thrust_is_continuous_where_a_stalled_section_has_coexisting_roots():
    """The 0.02 R station windmills deeply stalled here (alpha -41 to -73 deg): its residual has
    three roots (0.716, 1.076 and 1.276 rad, phi0 = 1.496 rad, negative loading). The root taken is
    the first sign change from phi0 (docs/method.md section 2.2), 1.276 rad on both sides of this
    speed, where a root chosen by the first guess once jumped to 0.716 rad."""
    rotor, _ = rotor_of(STALLED_ROOT)
    v = 14.007061919317737  # [m/s]; 52 m/s tip speed, windmilling (thrust about -103.5 N)
    T = axial_thrust(rotor)(v + np.array([-1e-3, -1e-4, 1e-4, 1e-3]))
    wide, narrow = T[3] - T[0], T[2] - T[1]
    # smooth: the central difference over 2e-4 m/s is a tenth of that over 2e-3 m/s (to the third
    # derivative's terms, about 1e-9 of it); a jump between roots (0.01 N or more) would break it
    assert narrow == pytest.approx(0.1 * wide, rel=1e-4), f"{T}"
    for x in (v - 1e-3, v + 1e-3):
        assert solve(rotor, FlightState(velocity=x)).elements.phi[0, 0] == pytest.approx(1.276, abs=1e-3)


FLOORED_HUB = {"flight": {"velocity_m_s": 0.0}, "rotor": [{
    "name": "r", "blades": 1, "radius_m": 1.0, "hub_radius_m": 0.125, "rpm": 500.0,
    "sections": {"r_R": [0.125, 0.25, 0.5, 0.75, 1.0], "chord_R": [0.25] * 5, "twist_deg": [0.5, 0.0, 0.0, 0.0, 0.0]},
    "airfoil": {"cl_alpha_per_rad": 2.0, "alpha0_deg": 1.0, "cl_max": 1.0, "cl_min": -1.0, "cd0": 0.03125}}]}


def test_floored_hub_station_with_negative_loading_converges():
    rotor, _ = rotor_of(FLOORED_HUB)
    s = solve(rotor, FlightState())  # hover; the hub station's pitch 0.5 deg is below alpha0 = 1 deg
    # with F floored at 1e-6 the root is cl of order 1e-5 (8 pi r F q w / (B c W)), not exactly 0:
    # alpha within 1e-4 rad of alpha0 (it once failed to converge: the bracket's far end had the
    # wrong sign while F was floored at 1e-12)
    assert s.elements.phi[0, 0] == pytest.approx(math.radians(0.5 - 1.0), abs=1e-4)


SPIKE = {"flight": {"velocity_m_s": 0.0}, "rotor": [{
    "name": "r", "blades": 2, "radius_m": 1.0, "rpm": 500.0, "collective_deg": 1.0,
    "sections": {"r_R": [0.02, 0.5, 1.0], "chord_R": [0.25] * 3, "twist_deg": [2.0, 0.0, 0.0]},
    "airfoil": {"cl_alpha_per_rad": 2.0, "alpha0_deg": 0.0, "cl_max": 0.5, "cl_min": -0.5, "cd0": 0.03125}}]}


def test_where_cl_vanishes_at_phi0_the_section_has_three_states_and_takes_the_one_on_the_loading_side():
    """The 0.02 R station in axial descent at 19.98 m/s sees alpha = 90 deg at phi0, where the flat
    plate's cl passes through zero as the speed changes. Its residual has three roots: -2.024 rad
    below phi0 = -1.518 rad, the zero-load root at phi0 itself (w = 0), and -0.838 rad above. Three
    states the section can be in; the solver takes the first sign change on the side of the
    loading's sign, so as cl(theta - phi0) changes sign the station moves between the outer two
    (a physical switch of branch, 0.01 % of the thrust), and never returns phi0 where cl0 is zero
    only to rounding (cl0 = 7e-17 at v; once it did, for a window of about 1e-15 m/s)."""
    rotor, _ = rotor_of(SPIKE)
    v = -19.98171961343652  # [m/s], descent
    states = {x: solve(rotor, FlightState(velocity=x)) for x in (v - 1e-9, v, v + 1e-9)}
    phi = {x: float(s.elements.phi[0, 0]) for x, s in states.items()}
    assert phi[v - 1e-9] == pytest.approx(-2.0237, abs=1e-4)  # cl0 = -3e-12: below phi0
    assert phi[v] == pytest.approx(-0.8379, abs=1e-4)  # cl0 = +7e-17: above phi0, not phi0
    assert phi[v + 1e-9] == pytest.approx(phi[v], abs=1e-9)
    T = [s.thrust for s in states.values()]
    assert max(T) - min(T) < 1e-3 * abs(T[0])


def test_tiny_negative_tip_pitch_in_hover_solves_on_both_kernels():
    """Found by the first property test: the compiled kernel raised ZeroDivisionError where the
    NumPy path clips the first guess (2 c / (b - sqrt(b^2 + 4 A c)) with c -> -0)."""
    from coaxprop.core import kernel

    case = {"rotor": [{"name": "r", "blades": 1, "radius_m": 1.0, "rpm": 500.0,
                       "sections": {"r_R": [0.02, 1.0], "chord_R": [0.25, 0.25], "twist_deg": [0.0, -5e-133]},
                       "airfoil": {"cl_alpha_per_rad": 2.0, "alpha0_deg": 0.0, "cl_max": 1.0, "cl_min": -1.0,
                                   "cd0": 0.03125}}]}
    before = kernel._mode
    try:
        torques = []
        for mode in ("auto", "numpy"):
            kernel.set_mode(mode)
            torques.append(coaxprop.solve_case(case)["rotors"]["r"]["torque_Nm"])
    finally:
        kernel.set_mode(before)
    assert torques[0] == pytest.approx(torques[1], rel=1e-9)
