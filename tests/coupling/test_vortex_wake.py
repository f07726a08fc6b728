"""The prescribed vortex wake (coupling/vortex, docs/vortex-wake.md): Biot-Savart against closed
forms, the Vatistas core's limits, Landgrebe's geometry, Harrington rotor 1 alone against its
measured CT-CP, the coaxial pair torque-balanced, the co-rotating index angle's period, bad input."""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import coaxprop.coupling.vortex.geometry as geometry
from coaxprop.case.parse import load_case
from coaxprop.case.solve import coaxial_options
from coaxprop.core.solver import solve
from coaxprop.coupling.coaxial.wake import landgrebe_contraction, landgrebe_wake_age
from coaxprop.coupling.vortex.biot_savart import grouped_velocity, segment_velocity
from coaxprop.coupling.vortex.core_model import core_radius, vatistas_factor, vatistas_swirl
from coaxprop.coupling.vortex.coupling import solve_vortex_coaxial
from coaxprop.coupling.vortex.geometry import WakeShape, crossing, force_free_far_rates, trailer_paths
from coaxprop.coupling.vortex.rotor import solve_vortex_rotor
from coaxprop.coupling.vortex.skewed import skewed_influence, solve_skewed_vortex_rotor
from coaxprop.coupling.vortex.wake import RotorWake, WakeNumerics

DATA = Path(__file__).resolve().parents[2] / "src" / "coaxprop" / "data"
MEASURED = Path(__file__).resolve().parents[1] / "data" / "harrington_rotor1_single_hover.csv"
APC = Path(__file__).resolve().parents[1] / "data" / "apce_10x5_5400rpm.toml"


def test_straight_segment_matches_its_closed_form():
    # v = Gamma / (4 pi h) (cos theta_1 - cos theta_2), normal to the plane of the segment and the point
    a, b, p = np.array([[0.0, 0.0, 0.0]]), np.array([[1.0, 0.0, 0.0]]), np.array([[0.3, 0.5, 0.0]])
    c1, c2 = 0.3 / math.hypot(0.3, 0.5), -0.7 / math.hypot(0.7, 0.5)
    v = segment_velocity(p, a, b, 0.0)[0, 0]
    assert v[2] == pytest.approx((c1 - c2) / (4.0 * math.pi * 0.5), rel=1e-13)
    assert abs(v[0]) + abs(v[1]) < 1e-15


def test_compiled_kernel_gives_the_numpy_formula():
    rng = np.random.default_rng(1)
    p, a, b = rng.random((7, 3)), rng.random((11, 3)), rng.random((11, 3))
    ref = segment_velocity(p, a, b, 0.05).sum(axis=1)
    got = grouped_velocity(p, a, b, 0.05, np.zeros(11, dtype=int), 1)[:, :, 0]
    assert np.allclose(got, ref, rtol=1e-12, atol=1e-14)


def test_ring_of_segments_gives_the_ring_vortex_centre_velocity():
    # Gamma / (2 R) at the centre; an inscribed 720-gon induces (pi/n) / tan(pi/n) times more
    R, n = 2.0, 720
    th = np.linspace(0.0, 2.0 * math.pi, n + 1)
    x = np.stack([R * np.cos(th), R * np.sin(th), 0.0 * th], -1)
    v = segment_velocity(np.zeros((1, 3)), x[:-1], x[1:], 0.0).sum(axis=1)[0]
    assert v[2] == pytest.approx(1.0 / (2.0 * R), rel=1e-5)


def test_long_helix_gives_the_vortex_cylinder():
    # a semi-infinite helix of pitch P: the cylinder of gamma = Gamma / P; at the centre of its start
    # plane u = gamma / 2, deep inside u = gamma (core -> 0; 400 turns stand for the infinite one)
    P, turns, per = 0.5, 400, 72
    age = np.linspace(0.0, 2.0 * math.pi * turns, turns * per + 1)
    x = np.stack([np.cos(age), np.sin(age), P * age / (2.0 * math.pi)], -1)
    pts = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 50.0]])
    u = segment_velocity(pts, x[:-1], x[1:], 1e-9).sum(axis=1)[:, 2]
    assert abs(u[0]) == pytest.approx(0.5 / P, rel=2e-3)
    assert abs(u[1]) == pytest.approx(1.0 / P, rel=2e-3)


def test_vatistas_core_limits():
    # far away the potential vortex, inside solid-body rotation, the peak at the core radius
    assert vatistas_factor(100.0, 0.1) == pytest.approx(1.0, abs=1e-8)
    assert vatistas_swirl(1e-4, 0.1, 1.0) / 1e-4 == pytest.approx(1.0 / (2.0 * math.pi * 0.01), rel=1e-8)
    h = np.linspace(0.01, 0.5, 4901)
    assert h[np.argmax(vatistas_swirl(h, 0.1, 1.0))] == pytest.approx(0.1, abs=1e-4)
    # Squire's growth: r_c^2 - r_0^2 grows linearly with the age, 4 alpha delta nu / Omega
    r1, r2 = core_radius(1.0, 0.01, 5.0, 1.5e-5, 40.0), core_radius(2.0, 0.01, 5.0, 1.5e-5, 40.0)
    assert (r2**2 - 1e-4) == pytest.approx(2.0 * (r1**2 - 1e-4), rel=1e-12)


def test_tip_vortex_path_follows_landgrebe():
    shape = WakeShape(CT=0.004, sigma=0.0272, twist_deg_per_R=0.0, blades=2, convection=0.0, r_peak=3.0)
    age = np.array([0.0, 1.0, math.pi, 6.0])
    r, z, _ = trailer_paths([3.81], 3.81, shape, age)
    assert np.allclose(r[0] / 3.81, [landgrebe_contraction(0.004, float(a)) for a in age], rtol=1e-14)
    k1, k2 = 0.25 * 0.004 / 0.0272, 1.41 * math.sqrt(0.002)
    expect = np.where(age <= math.pi, k1 * age, k1 * math.pi + k2 * (age - math.pi))
    assert np.allclose(z[0] / 3.81, expect, rtol=1e-14)
    # the crossing of a plane 0.186 R down: Landgrebe's wake age and r_c (the momentum model's)
    r_c, psi = crossing(shape, 3.81, 0.186 * 3.81)
    assert psi == pytest.approx(landgrebe_wake_age(0.004, 0.0272, 0.0, 2, 0.186), rel=1e-14)
    assert r_c == pytest.approx(landgrebe_contraction(0.004, psi), rel=1e-14)


@pytest.mark.parametrize("blades", [8, 32])
def test_uniform_circulation_in_a_rigid_momentum_wake_gives_the_actuator_disk(monkeypatch, blades):
    # Uniform Gamma on B blades, a rigid uncontracted helix descending at the momentum-theory inflow
    # lambda_h: the wake is a vortex cylinder of gamma = B Gamma / P, P = 2 pi lambda_h R, and the
    # induction at the disk is gamma / 2 = v_h (far wake 2 v_h); with few blades the lifting line sees
    # more near the root trailer, so only the span from 0.36 R to the panel before the tip is checked.
    # R = Omega = 1, Gamma = 1.
    monkeypatch.setattr(geometry, "tip_contraction",
                        lambda CT, age, scale=1.0: np.ones_like(np.asarray(age, dtype=float)))
    lam = 0.05
    shape = WakeShape(CT=0.0, sigma=1.0, twist_deg_per_R=0.0, blades=blades, convection=lam, r_peak=0.0)
    rb = np.linspace(0.2, 1.0, 21)
    wake = RotorWake(s=1, z0=0.0, psi0=0.0, rb=rb, radius=1.0, shape=shape, omega=1.0, nu=1e-5, tip_chord=0.01,
                     gamma_core=0.0, numerics=WakeNumerics(turns=4, per_turn=72, core_radius_c=0.01,
                                                           far_wake_descent="landgrebe"))
    r = 0.5 * (rb[1:] + rb[:-1])
    v = wake.influence(np.stack([r, 0.0 * r, 0.0 * r], -1)) @ np.ones(r.size)
    v_h = blades / (2.0 * 2.0 * math.pi * lam)
    assert np.allclose(v[4:-1, 2], v_h, rtol=5e-3)  # 4 turns + the cylinder; the tip panel sees its trailer
    # the same without the far-wake cylinder but 40 turns: the cylinder closure carries B Gamma / P
    long = dataclasses.replace(wake, numerics=dataclasses.replace(wake.numerics, turns=40, far_wake=False))
    v40 = long.influence(np.stack([r, 0.0 * r, 0.0 * r], -1)) @ np.ones(r.size)
    assert np.allclose(v40[4:-1, 2], v[4:-1, 2], rtol=5e-3)


def test_force_free_far_wake_descends_at_the_momentum_inflow():
    # one trailer of a uniformly loaded rotor: c = B Gamma / (Omega R^2) = 2 pi CT, rate = sqrt(CT / 2)
    CT = 0.004
    (rate,) = force_free_far_rates([2.0 * math.pi * CT], 1, 1.0, 1.0, 0.0)
    assert rate == pytest.approx(math.sqrt(CT / 2.0), rel=1e-14)
    # in climb the vortex moves with the climb speed plus half its jump: rate^2 - lambda_c rate - c / (4 pi) = 0
    (rate,) = force_free_far_rates([2.0 * math.pi * CT], 1, 1.0, 1.0, 0.03)
    assert rate**2 - 0.03 * rate - CT / 2.0 == pytest.approx(0.0, abs=1e-15)
    # an inner trailer of opposite sign moves with the tip cylinder's full velocity plus half its own jump
    tip, inner = 2.0 * math.pi * CT, -0.3 * 2.0 * math.pi * CT
    rates = force_free_far_rates([inner, tip], 1, 1.0, 1.0, 0.0)
    U = tip / (2.0 * math.pi * rates[1])
    assert rates[0] == pytest.approx(U + inner / (4.0 * math.pi * rates[0]), rel=1e-12)


def test_lifting_line_tip_circulation_falls_with_the_tip_panel():
    # a lifting line's circulation vanishes at the tip: with cosine panels the last control point's
    # Gamma over the peak falls as the panels are refined (Gamma ~ sqrt(R - r) near the tip)
    case = load_case(DATA / "harrington_rotor1_single.toml")
    rotor = case.rotors[0].replace(collective=math.radians(8.0))
    tip = []
    for n in (20, 40):
        g = solve_vortex_rotor(rotor, case.flight, case.environment, panels=n).gamma
        tip.append(g[-1] / g.max())
    assert tip[1] < 0.75 * tip[0]
    assert tip[1] < 0.25


def test_single_rotor_converges_at_high_collective():
    # 12 and 14 deg used to cycle between two Newton iterates (the polar's stall kink); at 16 deg the
    # Newton iteration from zero circulation ran onto the stalled branch (the analytic polar falls beyond
    # cl_max at 14 deg): thrust rises with collective and flattens once the outboard sections stall
    case = load_case(DATA / "harrington_rotor1_single.toml")
    T = [solve_vortex_rotor(case.rotors[0].replace(collective=math.radians(c)), case.flight,
                            case.environment).solution.thrust for c in (10.0, 12.0, 14.0, 16.0, 18.0)]
    assert T[0] < T[1] < T[2] < T[3] < T[4]
    assert T[4] - T[3] < T[3] - T[2]


def test_skewed_uniform_wake_gives_colemans_gradient(monkeypatch):
    # Uniform Gamma = 1 on 32 blades in a rigid uncontracted helix carried by the in-plane flow mu and the
    # descent lambda: a skewed vortex cylinder, chi = atan(mu / lambda), whose turns lie 2 pi sqrt(lambda^2 +
    # mu^2) apart along its axis (R = Omega = 1). At the disk the induced axial velocity is about
    # gamma / 2 = B / (4 pi sqrt(lambda^2 + mu^2)) and rises towards the wake's side as 1 + k (x / R),
    # k = tan(chi / 2) (Coleman, Feingold & Stempin 1945). 12 turns without the closing cylinders.
    monkeypatch.setattr(geometry, "tip_contraction",
                        lambda CT, age, scale=1.0: np.ones_like(np.asarray(age, dtype=float)))
    B, lam, chi = 32, 0.05, math.radians(30.0)
    mu = lam * math.tan(chi)
    shape = WakeShape(CT=0.0, sigma=1.0, twist_deg_per_R=0.0, blades=B, convection=lam, r_peak=0.0)
    rb = np.linspace(0.02, 1.0, 8)
    wake = RotorWake(s=1, z0=0.0, psi0=0.0, rb=rb, radius=1.0, shape=shape, omega=1.0, nu=1e-5, tip_chord=0.01,
                     gamma_core=0.0, numerics=WakeNumerics(turns=12, per_turn=72, core_radius_c=0.01, far_wake=False,
                                                           far_wake_descent="landgrebe"))
    r = 0.5 * (rb[1:] + rb[:-1])
    G = skewed_influence(wake, SimpleNamespace(r=r), np.array([mu, 0.0, lam]), 1)
    w = (G[0] @ np.ones(G.shape[2])).reshape(B, r.size)
    i = int(np.argmin(np.abs(r - 0.5)))
    rear, front = w[0, i], w[B // 2, i]  # the blade at psi = 0 points along the in-plane flow, to the wake
    assert np.mean(w[:, i]) == pytest.approx(B / (4.0 * math.pi * math.hypot(lam, mu)), rel=0.03)
    assert (rear - front) / (rear + front) / r[i] == pytest.approx(math.tan(0.5 * chi), rel=0.12)


def test_skewed_wake_at_vanishing_incidence_is_the_axial_wake():
    # the ring-lattice wake at M azimuths with no in-plane flow: every azimuth's circulation equal, the
    # shed segments carry nothing, thrust and power those of the steady solver
    case = load_case(APC)
    rotor = case.rotors[0]
    V = 0.5 * rotor.rpm / 60.0 * 2.0 * rotor.radius
    numerics = WakeNumerics(turns=2.0, per_turn=24)
    flight = dataclasses.replace(case.flight, velocity=V, inflow_angle=math.radians(1e-7))
    sk = solve_skewed_vortex_rotor(rotor, flight, case.environment, numerics, panels=16, phases=3)
    ax = solve_vortex_rotor(rotor, dataclasses.replace(case.flight, velocity=V), case.environment, numerics, panels=16)
    assert sk.solution.thrust == pytest.approx(ax.solution.thrust, rel=1e-6)
    assert sk.solution.power == pytest.approx(ax.solution.power, rel=1e-6)
    assert np.ptp(sk.gamma, axis=0).max() < 1e-6 * sk.gamma.max()


def test_skewed_wake_gives_the_fore_aft_gradient_by_itself():
    # a propeller at 20 deg incidence: the wake trailing aft induces more downwash over the rear of the
    # disk, which unloads it: a pitching moment My against the advancing blade's Mx (of the sign the
    # momentum model's Coleman and Pitt-Peters gradients give), the wake skew angle near
    # atan(mu / lambda), and the thrust rising with incidence as the momentum model's does
    case = load_case(APC)
    rotor = case.rotors[0]
    V = 0.5 * rotor.rpm / 60.0 * 2.0 * rotor.radius
    numerics = WakeNumerics(turns=2.0, per_turn=24)
    out = {}
    for deg in (10.0, 20.0):
        flight = dataclasses.replace(case.flight, velocity=V, inflow_angle=math.radians(deg))
        out[deg] = solve_skewed_vortex_rotor(rotor, flight, case.environment, numerics, panels=16, phases=3)
        pp = solve(rotor.replace(inflow_gradient="pitt_peters"), flight, case.environment)
        s = out[deg].solution
        assert s.hub_moment[0] > 0.0 and np.sign(s.hub_moment[1]) == np.sign(pp.hub_moment[1]) == -1.0
        assert np.sign(s.hub_force[1]) == np.sign(pp.hub_force[1])
        mu, lam = V * math.sin(math.radians(deg)), V * math.cos(math.radians(deg))
        assert math.degrees(out[deg].skew_angle) == pytest.approx(math.degrees(math.atan2(mu, lam)), abs=1.5)
    assert out[10.0].solution.thrust < out[20.0].solution.thrust


def test_peak_vertex_recovers_a_parabolas_vertex():
    r = np.array([0.1, 0.3, 0.45, 0.7, 0.8, 0.95])
    g = 2.0 - 5.0 * (r - 0.52) ** 2
    assert geometry.peak_vertex(r, g) == pytest.approx((0.52, 2.0), rel=1e-12)


def test_tip_shares_are_continuous_as_the_peak_moves_a_panel():
    # the outermost peak of a circulation that shifts outward steadily passes several control points;
    # the shares (0 inboard of the peak, 1 beyond the centroid of the outboard circulation) move by
    # steps proportional to the shift, with no jump where the peak changes panel
    edges = np.linspace(0.2, 1.0, 21)
    r = 0.5 * (edges[1:] + edges[:-1])
    shifts = np.linspace(0.0, 0.1, 201)
    w = np.array([geometry.tip_shares(edges, r, np.sqrt(np.maximum(1.0 - r, 0.0)) * (r - 0.2 * r**2 + s * r**3))
                  for s in shifts])
    assert np.max(np.abs(np.diff(w, axis=0))) < 20.0 * (shifts[1] - shifts[0])
    assert w[0, 0] == 0.0 and w[0, -1] == 1.0
    # the centroid rule: Gamma = 1 on the panels up to 0.6 and 0.5 beyond, a plateau to the first control
    # point (0.22): r_v = r_p + int_(r_p)^R Gamma dr / Gamma_p = 0.22 + 0.38 + 0.2 = 0.8
    w = geometry.tip_shares(edges, r, np.where(r < 0.6, 1.0, 0.5))
    assert np.allclose(w, np.clip((edges - 0.22) / (0.8 - 0.22), 0.0, 1.0), rtol=1e-12)


def test_harrington_induced_power_factor_is_at_least_near_ideal():
    # kappa = (CP - CP_profile) / (CT^1.5 / sqrt 2): a lifting line in a wake that carries the momentum
    # of its thrust cannot beat ideal momentum theory by much; with Landgrebe's far wake it was 0.83
    case = load_case(DATA / "harrington_rotor1_single.toml")
    r = case.rotors[0].replace(collective=math.radians(8.0))
    s = solve_vortex_rotor(r, case.flight, case.environment).solution
    el, b, env = s.elements, s.blade, s.environment
    q = env.density * math.pi * r.radius**2 * (r.omega * r.radius) ** 2
    dr = np.diff(solve_vortex_rotor(r, case.flight, case.environment).blade.rb)
    profile = float(np.sum(0.5 * env.density * el.W[0] ** 2 * b.chord * el.cd[0] * np.cos(el.phi[0]) * b.r * dr)
                    ) * b.blades * r.omega
    CT, CP, CP0 = s.thrust / q, s.power / (q * r.omega * r.radius), profile / (q * r.omega * r.radius)
    assert (CP - CP0) / (CT**1.5 / math.sqrt(2.0)) > 0.93


def test_harrington_rotor_alone_within_10_percent_of_measured_power():
    # Harrington (1951) rotor 1 alone, hover: CP at the solved CT against the measured curve
    # (interpolated). 10 %: the measured points scatter by about 5 %, and the prescribed wake
    # with this polar is 4-7 % low (docs/vortex-wake.md)
    case = load_case(DATA / "harrington_rotor1_single.toml")
    d = np.loadtxt(MEASURED, delimiter=",", skiprows=1)
    rotor = case.rotors[0]
    for coll in (6.0, 10.0):
        r = rotor.replace(collective=math.radians(coll))
        s = solve_vortex_rotor(r, case.flight, case.environment).solution
        q = case.environment.density * math.pi * r.radius**2 * (r.omega * r.radius) ** 2
        CT, CP = s.thrust / q, s.power / (q * r.omega * r.radius)
        assert CT < d[-1, 0]
        assert CP == pytest.approx(np.interp(CT, d[:, 0], d[:, 1]), rel=0.10)


def test_coaxial_pair_on_vortex_wakes_is_torque_balanced_at_the_required_thrust():
    case = load_case(DATA / "harrington_rotor1_coaxial.toml")
    up, lo = case.rotors
    o = dataclasses.replace(coaxial_options(case, up), interference="vortex_wake")
    c = solve_vortex_coaxial(up, lo, o, case.flight, case.environment)
    q = case.environment.density * math.pi * up.radius**2 * (up.omega * up.radius) ** 2
    assert (c.upper.thrust + c.lower.thrust) / q == pytest.approx(0.004, rel=1e-9)
    assert abs(c.upper.torque - c.lower.torque) <= 1e-9 * c.upper.torque
    # the upper wake crosses the lower plane inside the disk, less contracted than Landgrebe's r_c alone
    # (the lower rotor's induction carries it down faster)
    assert c.landgrebe_r_c_R < c.contraction.r_c_R < 1.0


def test_co_rotating_index_angle_repeats_every_blade_passage():
    case = load_case(DATA / "harrington_rotor1_coaxial.toml")
    up, lo = case.rotors
    lo = lo.replace(rotation=up.rotation)
    base = dataclasses.replace(coaxial_options(case, up), interference="vortex_wake", trim="none", thrust=None,
                               wake_turns=2.0, wake_segments_per_turn=24)

    def thrusts(deg):
        c = solve_vortex_coaxial(up, lo, dataclasses.replace(base, index_angle=math.radians(deg)), case.flight,
                                 case.environment)
        return np.array([c.upper.thrust, c.lower.thrust])

    a, b, other = thrusts(30.0), thrusts(210.0), thrusts(120.0)
    assert np.allclose(a, b, rtol=1e-8)  # two blades: period 180 deg
    assert abs(other[1] - a[1]) > 1e-4 * a[1]  # and the angle does matter


HV = (DATA / "harrington_rotor1_coaxial.toml").read_text()


@pytest.mark.parametrize("extra,key", [
    ('interference = "free_vortex"', "coaxial.interference"),
    ("index_angle_deg = 30.0", "coaxial.index_angle_deg"),  # with the momentum model
    ('interference = "vortex_wake"\nindex_angle_deg = 30.0', "coaxial.index_angle_deg"),  # counter-rotating
])
def test_bad_vortex_wake_input_is_refused_naming_the_key(run_cli, tmp_path, extra, key):
    (tmp_path / "c.toml").write_text(HV + extra + "\n")
    p = run_cli("solve", "c.toml", cwd=tmp_path)
    assert p.returncode == 2, p.stderr
    assert p.stderr.startswith(f"error: {key}: ") and len(p.stderr.splitlines()) == 1, p.stderr


def test_peak_vertex_is_continuous_as_a_dip_inboard_of_the_outer_peak_fills_in():
    # an inboard maximum (1.0 at 0.4) higher than the outer one (0.95 at 0.6), a dip between them rising
    # from 0.85 to 1.0: at 0.95 the outer maximum stops being one and the scan alone jumps to the inboard
    # peak (by 0.2 here); the blend s = (1.0 - 0.95) / (1.0 - dip) moves the peak there continuously
    r = np.array([0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8])
    dips = np.linspace(0.85, 1.0, 301)
    peaks = np.array([geometry.peak_vertex(r, np.array([0.5, 0.8, 1.0, d, 0.95, 0.6, 0.2])) for d in dips])
    assert np.max(np.abs(np.diff(peaks[:, 0]))) < 0.01 and np.max(np.abs(np.diff(peaks[:, 1]))) < 0.01
    assert 0.45 < peaks[0, 0] < 0.55  # s about 1/3 of the way from the outer vertex (0.59) to the inner (0.41)
    assert peaks[-1, 0] == pytest.approx(0.45, rel=1e-9)  # the dip level with the inner peak: midway, as before
    # where the inboard circulation is not higher than the outer maximum, the outer maximum alone
    g = np.array([0.5, 0.8, 0.9, 0.85, 0.95, 0.6, 0.2])
    x, y = r[3:6], g[3:6]
    a, b, _ = np.polyfit(x - x[1], y, 2)
    assert geometry.peak_vertex(r, g)[0] == pytest.approx(0.6 - b / (2.0 * a), rel=1e-12)
