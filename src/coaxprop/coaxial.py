"""Coaxial pair: each rotor in the other's induced flow, iterated to a converged, trimmed state.

METHOD.md section 5. The upper rotor u sits at z = 0, the lower rotor l a spacing z_ul downstream
on the same axis. Each outer iteration:

1. solve the upper rotor in the lower rotor's induced field (`lower_induction_field`);
2. find the contracted radius r_c of its wake at the lower plane (wake.py, or given);
3. solve the lower rotor with the upper slipstream on its inner part (`slipstream_field`), with a
   double section at r_c;
4. take the lower rotor's mean induced axial velocity U_lz0 for the next upper solve,
and, folded into the same loop, one secant (Broyden) step of the trim variables (METHOD 5.5).
Everything else is a function of r_c and U_lz0 (and the trim variables), so the loop stops when
these change by less than the tolerance and the trim residuals vanish.

Named options (defaults after METHOD.md, the reasons in docs/coaxial.md):
- slipstream = "annulus_mean" (F w_u crosses to the lower rotor) | "blade" (w_u, the seed's);
- swirl = "angular_momentum" (2 sqrt(A/A_c) times the disk swirl) | "seed" (A/A_c) | "none";
- lower_on_upper = "radial" (vortex cylinder with its radial variation) | "on_axis" (the seed's
  on-axis value over the whole disk) | "none";
- r_c from Landgrebe, or given as wake_contraction_r_R;
- coupling = False removes both fields (each rotor then solves exactly as it would alone; the
  trim and r_c, which the wake would have, are still computed): the reference for interference.
Oblique flight: the contracted wake is carried in the disk plane by the freestream's in-plane
component for the wake age psi_w / Omega (a rigidly skewed wake); the lower rotor then sees the
slipstream on an offset circle, and the double section at r_c applies only when the offset is 0.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Sequence

import numpy as np

from .errors import CaseError, ConvergenceError
from .flow import Environment, FlightState, InflowField, Mount, freestream_in_rotor_axes
from .metrics import ideal_induced_power_coefficient
from .rotor import Rotor
from .solver import RotorSolution, solve
from .wake import Contraction, landgrebe_contraction, landgrebe_wake_age, vortex_cylinder_axial

SLIPSTREAM = ("annulus_mean", "blade")
SWIRL = ("angular_momentum", "seed", "none")
LOWER_ON_UPPER = ("radial", "on_axis", "none")
TRIMS = ("none", "torque")
TRIM_BY = ("collective", "rpm")
ACCELERATION = ("broyden", "none")
KAPPA_INT = {"torque": 1.2657, "none": 1.2808}  # Leishman & Ananthan's interference factors
# A trim whose largest scaled residual stays above TRIM_STALL_FLOOR and has not fallen by
# TRIM_STALL_GAIN (relative) over TRIM_STALL_ITERATIONS outer iterations is refused as unreachable:
# past the pair's maximum thrust (blade stall) the secant steps cycle without ever reaching the
# variables' limits. A feasible trim gains orders of magnitude in that many iterations; within
# the floor a relaxed coupling may hold the residual for a while, so only the far-off count.
TRIM_STALL_ITERATIONS = 20
THRUSTLESS_ITERATIONS = 40  # trim passes with a thrustless upper rotor (in all) before the state is refused
TRIM_STALL_GAIN = 1e-3
TRIM_STALL_FLOOR = 1e-2


@dataclass(frozen=True)
class CoaxialOptions:
    """How the pair is coupled and trimmed (module docstring; docs/coaxial.md)."""

    spacing: float  # axial distance between the rotor planes [m]
    slipstream: str = "annulus_mean"
    swirl: str = "angular_momentum"
    lower_on_upper: str = "radial"
    r_c_R: float | None = None  # contracted wake radius over the upper radius, or None: Landgrebe
    trim: str = "none"  # "none" | "torque"
    trim_by: str = "collective"  # "collective" | "rpm"
    thrust: float | None = None  # required total thrust [N] (trims both rotors), or None
    thrust_key: str = "thrust_N"  # the case key the required thrust came from (for errors)
    tolerance: float = 1e-10
    max_iterations: int = 200
    relaxation: float = 1.0  # under-relaxation of U_lz0 (acceleration = "none" only)
    acceleration: str = "broyden"  # "broyden" | "none"
    coupling: bool = True  # False: no field from either rotor acts on the other


@dataclass(frozen=True)
class CoaxialSolution:
    """A converged coaxial pair: both rotor solutions, the coupling state, the history."""

    upper: RotorSolution
    lower: RotorSolution
    options: CoaxialOptions
    contraction: Contraction
    wake_offset: np.ndarray  # in-plane offset of the contracted wake at the lower plane [m]
    lower_mean_induced: float  # U_lz0 [m/s]
    iterations: int
    history: dict


def rotor_twist_rate_deg(rotor: Rotor) -> float:
    """Linear twist theta_tw [deg per R]: (beta_tip - beta_hub) / (r_tip - r_hub) over the blade."""
    b = rotor.blade
    return math.degrees(b.twist[-1] - b.twist[0]) / (b.r_R[-1] - b.r_R[0])


def annulus_induced(s: RotorSolution, slipstream: str = "annulus_mean"):
    """Azimuth-mean induced axial and swirl velocities at the rotor's sections [m/s]:
    F w cos(phi), F w sin(phi) (annulus mean) or w cos(phi), w sin(phi) (blade value)."""
    el = s.elements
    scale = el.F if slipstream == "annulus_mean" else 1.0
    return (scale * el.w * np.cos(el.phi)).mean(axis=0), (scale * el.w * np.sin(el.phi)).mean(axis=0)


def mean_induced_axial(s: RotorSolution) -> float:
    """U_lz0: area-weighted mean over the bladed disk of the annulus-mean induced axial velocity
    F w cos(phi) [m/s] (the rotor's own induction only)."""
    wz, _ = annulus_induced(s, "annulus_mean")
    r = s.blade.r
    return float(np.trapezoid(wz * r, r) / np.trapezoid(r, r))


def wake_contraction(upper: RotorSolution, options: CoaxialOptions, provisional: bool = False) -> Contraction:
    """r_c / R_u at the lower plane and the wake age psi_w (Landgrebe, wake.py).

    The prescribed wake needs a thrusting upper rotor. provisional=True (a pass of a trim that is
    still moving the rotors) stands in an uncontracted wake (r_c = R, no skew) for one without
    thrust, so the trim can pass through such states; a converged pair must have thrust."""
    rotor = upper.rotor
    R, omega = rotor.radius, rotor.omega
    CT = upper.thrust / (upper.environment.density * math.pi * R**2 * (omega * R) ** 2)
    if not CT > 0.0:
        if provisional:
            return Contraction(r_c_R=1.0, psi_w=0.0, provisional=True)
        raise CaseError(f"rotor.{rotor.name}", f"the upper rotor of a coaxial pair must produce thrust for "
                        f"the prescribed wake model (got CT = {CT:.3g})")
    climb = float(upper.freestream[2]) / (omega * R)
    psi_w = landgrebe_wake_age(CT, rotor.blade.solidity(), rotor_twist_rate_deg(rotor), rotor.blade.blades,
                               options.spacing / R, climb)
    if not math.isfinite(psi_w):
        raise CaseError("coaxial.spacing_m", f"the upper rotor's wake does not reach the lower rotor in this "
                        f"state (descent rate too high for the prescribed wake; got spacing {options.spacing:g} m)")
    r_c = options.r_c_R if options.r_c_R is not None else landgrebe_contraction(CT, psi_w)
    return Contraction(r_c_R=r_c, psi_w=psi_w)


def slipstream_field(upper: RotorSolution, lower: Rotor, contraction: Contraction, options: CoaxialOptions,
                     offset=np.zeros(2)) -> InflowField:
    """The upper slipstream on the lower rotor (METHOD 5.3, the seed's eqs. 21, 22).

    Inside the contracted wake (distance rho <= r_c from its centre), an element maps to the upper
    radius r_u = rho R_u / r_c and receives U_z_add = (U_z + w_uz(r_u)) A / A_c - U_z (continuity of
    the total axial velocity; w_uz A / A_c in hover) and the swirl k w_ut(r_u) about the wake centre,
    k = 2 sqrt(A / A_c) (angular momentum) or A / A_c (seed), projected on the element's tangential
    direction: it adds to the relative speed of a counter-rotating lower rotor and subtracts from
    a co-rotating one. Outside: nothing.
    """
    Ru = upper.rotor.radius
    r_c = contraction.r_c_R * Ru
    area_ratio = (Ru / r_c) ** 2
    k_swirl = {"angular_momentum": 2.0 * math.sqrt(area_ratio), "seed": area_ratio, "none": 0.0}[options.swirl]
    wz, wt = annulus_induced(upper, options.slipstream)
    r_u, uz_free = upper.blade.r, float(upper.freestream[2])
    s_u, s_l = upper.rotor.rotation_sign, lower.rotation_sign
    dx, dy = float(offset[0]), float(offset[1])

    def field(r, psi):
        x, y = r * np.cos(psi) - dx, s_l * r * np.sin(psi) - dy
        rho = np.hypot(x, y)
        inside = rho <= r_c
        mapped = rho * (Ru / r_c)
        wz_at = np.interp(mapped, r_u, wz, left=0.0, right=0.0)
        wt_at = np.interp(mapped, r_u, wt, left=0.0, right=0.0)
        uz = np.where(inside, (uz_free + wz_at) * area_ratio - uz_free, 0.0)
        v = np.where(inside, k_swirl * wt_at, 0.0)
        # swirl along s_u z x rho_hat, projected: U_theta = -V . e_t, U_r = V . e_r
        inv = 1.0 / np.maximum(rho, 1e-300)
        vx, vy = -s_u * v * y * inv, s_u * v * x * inv
        c, s = np.cos(psi), np.sin(psi)
        ut = -(vx * -s + vy * s_l * c)
        ur = vx * c + vy * s_l * s
        return uz, ut, ur

    centred = dx == 0.0 and dy == 0.0
    jumps = (r_c,) if centred and r_c < lower.radius else ()
    return InflowField(field, jumps, axisymmetric=centred)


def lower_induction_field(mean_induced: float, lower_radius: float, options: CoaxialOptions) -> InflowField:
    """The lower rotor's induced axial velocity at the upper rotor (METHOD 5.4, the seed's eq. 19):
    its wake as a semi-infinite vortex cylinder, U_uzadd = U_lz0 g(r / R_l, z_ul / R_l), with the
    radial variation of g (radial) or its on-axis value 1 - z/sqrt(1 + z^2) everywhere (on_axis)."""
    h = options.spacing / lower_radius
    if options.lower_on_upper == "none" or mean_induced == 0.0:
        return InflowField(lambda r, psi: (0.0, 0.0, 0.0), axisymmetric=True)
    if options.lower_on_upper == "on_axis":
        value = mean_induced * float(vortex_cylinder_axial(0.0, h))
        return InflowField(lambda r, psi: (value, 0.0, 0.0), axisymmetric=True)
    return InflowField(lambda r, psi: (mean_induced * _cylinder_shape(r / lower_radius, h), 0.0, 0.0),
                       axisymmetric=True)


_shape_cache: dict = {}


def _cylinder_shape(r_R, h):
    """vortex_cylinder_axial, remembered for the last few radius arrays (the outer iteration asks
    for the same radii every pass)."""
    r_R = np.asarray(r_R, dtype=float)
    key = (r_R.shape, r_R.tobytes(), float(h))
    if key not in _shape_cache:
        if len(_shape_cache) > 64:
            _shape_cache.clear()
        _shape_cache[key] = vortex_cylinder_axial(r_R, h)
    return _shape_cache[key]


def wake_offset(upper: RotorSolution, contraction: Contraction) -> np.ndarray:
    """In-plane displacement of the contracted wake at the lower plane [m]: the freestream's
    in-plane component times the wake age psi_w / Omega (rotor axes x_r, y_r)."""
    return np.asarray(upper.freestream[:2]) * contraction.psi_w / upper.rotor.omega


class _Trim:
    """Trim variables folded into the outer iteration: a Broyden (secant) step per iteration."""

    def __init__(self, upper: Rotor, lower: Rotor, options: CoaxialOptions, state, env):
        self.options = options
        self.by_rpm = options.trim_by == "rpm"
        self.active = options.trim == "torque" or options.thrust is not None
        if options.trim == "torque" and upper.rotation == lower.rotation:
            raise CaseError("coaxial.trim", "torque balance needs counter-rotating rotors (got both "
                            f"{upper.rotation!r})")
        # which variables move: the lower's for torque alone, both for thrust (with or without torque)
        self.moving = ["lower"] if options.thrust is None else ["upper", "lower"]
        if options.thrust is not None and options.trim != "torque":
            self.moving = ["upper", "lower"]  # equal change of both to reach the thrust
        self.jacobian = None
        self.last = None
        self.stuck = 0
        self.max_rpm = min(env.speed_of_sound / r.radius * 30.0 / math.pi for r in (upper, lower))
        self.best = (math.inf, None)  # (largest scaled residual, description) closest to the trim
        self.since_best = 0

    def values(self, upper: Rotor, lower: Rotor) -> np.ndarray:
        get = (lambda r: r.rpm) if self.by_rpm else (lambda r: r.collective)
        return np.array([get(upper if m == "upper" else lower) for m in self.moving])

    def apply(self, upper: Rotor, lower: Rotor, x) -> tuple[Rotor, Rotor]:
        for m, v in zip(self.moving, x):
            change = {"rpm": float(v)} if self.by_rpm else {"collective": float(v)}
            if m == "upper":
                upper = upper.replace(**change)
            else:
                lower = lower.replace(**change)
        return upper, lower

    def residuals(self, su: RotorSolution, sl: RotorSolution) -> np.ndarray:
        g = []
        o = self.options
        if o.trim == "torque":
            g.append(su.torque - sl.torque)
        if o.thrust is not None:
            g.append(su.thrust + sl.thrust - o.thrust)
        if o.thrust is not None and o.trim != "torque":
            g.append(0.0)  # second variable: keep the collectives' (or rpms') difference
        return np.array(g)

    def scale(self, su: RotorSolution, sl: RotorSolution) -> np.ndarray:
        o = self.options
        s = []
        if o.trim == "torque":
            s.append(max(abs(su.torque), abs(sl.torque)))
        if o.thrust is not None:
            s.append(abs(o.thrust))
        if o.thrust is not None and o.trim != "torque":
            s.append(1.0)
        return np.array(s)

    def _sensitivities(self, rotor: Rotor, base: RotorSolution, fields, state, env):
        """d(thrust)/dx and d(torque)/dx of one rotor in the inflow of the first pass (x:
        collective [rad] or rpm), by a forward difference from that pass's solution."""
        if rotor.name not in self.moving_names:
            return 0.0, 0.0
        h = 1e-3 * rotor.rpm if self.by_rpm else math.radians(0.25)
        change = {"rpm": rotor.rpm + h} if self.by_rpm else {"collective": rotor.collective + h}
        b = solve(rotor.replace(**change), state, env, fields, guess=base)
        return (b.thrust - base.thrust) / h, (b.torque - base.torque) / h

    def initialise(self, upper, lower, su, sl, upper_fields, lower_fields, state, env):
        """The Jacobian of the trim residuals from the first pass: each moving rotor's own
        sensitivities (the cross-coupling through the wake is left to Broyden's updates)."""
        self.moving_names = {upper.name if m == "upper" else lower.name for m in self.moving}
        dTu, dQu = self._sensitivities(upper, su, upper_fields, state, env)
        dTl, dQl = self._sensitivities(lower, sl, lower_fields, state, env)
        o = self.options
        rows = []
        if o.trim == "torque":
            rows.append({"upper": dQu, "lower": -dQl})
        if o.thrust is not None:
            rows.append({"upper": dTu, "lower": dTl})
        if o.thrust is not None and o.trim != "torque":
            rows.append({"upper": 1.0, "lower": -1.0})
        self.jacobian = np.array([[row[m] for m in self.moving] for row in rows])

    def step(self, x, g):
        """The next trim variables from the residuals g at x (Broyden's update of the Jacobian)."""
        if self.last is not None:
            dx, dg = x - self.last[0], g - self.last[1]
            if np.dot(dx, dx) > 0.0:
                self.jacobian = self.jacobian + np.outer(dg - self.jacobian @ dx, dx) / np.dot(dx, dx)
        self.last = (x.copy(), g.copy())
        try:
            dx = -np.linalg.solve(self.jacobian, g)
        except np.linalg.LinAlgError:
            raise ConvergenceError("coaxial trim: singular sensitivity matrix (the trim variables do not "
                                   "change the residuals)") from None
        return self.limited(x, dx)

    def limited(self, x, dx):
        """x + dx with each step limited (5 deg of collective, 30 % of rpm)."""
        limit = 0.3 * np.abs(x) if self.by_rpm else np.full(np.shape(dx), math.radians(5.0))
        return x + np.clip(dx, -limit, limit)

    def stalled(self, g, su: RotorSolution, sl: RotorSolution) -> bool:
        """True when the trim, still more than TRIM_STALL_FLOOR away, has made no progress for
        TRIM_STALL_ITERATIONS iterations (the constants above)."""
        size = float(np.max(np.abs(g) / self.scale(su, sl)))
        if size < (1.0 - TRIM_STALL_GAIN) * self.best[0]:
            self.best = (size, f"thrust {su.thrust + sl.thrust:.5g} N, torques {su.torque:.5g} / {sl.torque:.5g} N m")
            self.since_best = 0
        else:
            self.since_best = self.since_best + 1 if size > TRIM_STALL_FLOOR else 0
        return self.since_best >= TRIM_STALL_ITERATIONS

    def bounded(self, x):
        """Collectives within -30..60 deg; rpm up to a sonic tip speed."""
        if self.by_rpm:
            return np.clip(x, 1.0, self.max_rpm)
        return np.clip(x, math.radians(-30.0), math.radians(60.0))


def solve_coaxial(upper: Rotor, lower: Rotor, options: CoaxialOptions, state: FlightState = FlightState(),
                  environment: Environment = Environment(), extra_fields: Sequence[InflowField] = ()) -> CoaxialSolution:
    """Solve the coupled, optionally trimmed pair (module docstring).

    The unknowns z = (U_lz0, trim variables) are found as the root of G(z) = (U_lz0' - U_lz0, trim
    residuals), where U_lz0' is the lower rotor's mean induced velocity after one pass. With
    acceleration = "broyden" (default) one Broyden step in z follows each pass, starting from the
    plain iteration (dG/dU = -1) and the rotors' isolated trim sensitivities; with "none" U_lz0 is
    under-relaxed by `relaxation` and the trim alone takes Broyden steps. Raises ConvergenceError
    (saying how far it got) when it does not converge, and CaseError for a trim that cannot be
    reached or a state the wake model cannot represent.
    """
    lower = place_lower(upper, lower, options.spacing)
    trim = _Trim(upper, lower, options, state, environment)
    tip_speed = lower.omega * lower.radius
    U_lz0, r_c = 0.0, None
    su = sl = None
    history = {k: [] for k in ("r_c_R", "U_uzadd_m_s", "upper_thrust_N", "lower_thrust_N", "upper_torque_Nm",
                               "lower_torque_Nm", "upper_collective_deg", "lower_collective_deg",
                               "upper_rpm", "lower_rpm")}
    joint = options.acceleration == "broyden"
    jac = None
    last = None
    thrustless = 0
    for it in range(1, options.max_iterations + 1):
        up_field = lower_induction_field(U_lz0 if options.coupling else 0.0, lower.radius, options)
        up_fields = [up_field, *extra_fields] if options.coupling else list(extra_fields)
        # the warm start changes a root's last bits only; uncoupled, each rotor is solved as it
        # would be alone, bit for bit (the reference for interference)
        warm = options.coupling
        su = solve(upper, state, environment, up_fields, guess=su if warm else None)
        con = wake_contraction(su, options, provisional=trim.active)
        offset = wake_offset(su, con)
        slip = [slipstream_field(su, lower, con, options, offset)] if options.coupling else []
        low_fields = [*slip, *extra_fields]
        sl = solve(lower, state, environment, low_fields, guess=sl if warm else None)
        U_new = mean_induced_axial(sl)
        if trim.active and trim.jacobian is None:
            trim.initialise(upper, lower, su, sl, up_fields, low_fields, state, environment)
        _record(history, con, up_field, su, sl, upper, lower)
        steady = r_c is not None and abs(U_new - U_lz0) < options.tolerance * tip_speed
        coupled = not con.provisional and steady and abs(con.r_c_R - r_c) < options.tolerance
        g = trim.residuals(su, sl) if trim.active else np.zeros(0)
        trimmed = not trim.active or bool(np.all(np.abs(g) <= 1e-9 * trim.scale(su, sl)))
        thrustless += con.provisional
        if con.provisional and ((trimmed and steady) or thrustless >= THRUSTLESS_ITERATIONS):
            # the trim settled, or keeps running, where the upper rotor has no thrust: a state the
            # prescribed wake cannot represent, refused (CaseError) rather than iterated to the limit
            wake_contraction(su, options)
        if coupled and trimmed:
            return CoaxialSolution(upper=su, lower=sl, options=options, contraction=con, wake_offset=offset,
                                   lower_mean_induced=U_new, iterations=it, history=history)
        r_c = con.r_c_R
        U_change = abs(U_new - U_lz0)
        if trim.active and not trimmed and trim.stalled(g, su, sl):
            what, need = ((options.thrust_key, f"; the required {options.thrust:.5g} N is likely more than the "
                           "pair can give") if options.thrust is not None else ("trim", ""))
            raise CaseError(f"coaxial.{what}", f"the trim cannot be reached: no progress in "
                            f"{TRIM_STALL_ITERATIONS} iterations (closest: {trim.best[1]}{need})")
        x = trim.values(upper, lower) if trim.active else np.zeros(0)
        if joint:
            # scaled unknowns and residuals: U / (Omega R); trim residuals over their scales
            scale_g = trim.scale(su, sl) if trim.active else np.zeros(0)
            z = np.concatenate([[U_lz0 / tip_speed], x])
            G = np.concatenate([[(U_new - U_lz0) / tip_speed], g / np.where(scale_g > 0, scale_g, 1.0)])
            if jac is None:
                jac = np.zeros((z.size, z.size))
                jac[0, 0] = -1.0
                if trim.active:
                    jac[1:, 1:] = trim.jacobian / scale_g[:, None]
            elif last is not None:
                dz, dG = z - last[0], G - last[1]
                if np.dot(dz, dz) > 0.0:
                    jac = jac + np.outer(dG - jac @ dz, dz) / np.dot(dz, dz)
            last = (z, G)
            try:
                step = -np.linalg.solve(jac, G)
            except np.linalg.LinAlgError:
                if con.provisional:
                    wake_contraction(su, options)  # the trim stuck where the upper rotor has no thrust
                raise ConvergenceError("coaxial iteration: singular Jacobian of the coupled, trimmed "
                                       "problem (the trim variables do not change the residuals)") from None
            U_lz0 = (z[0] + step[0]) * tip_speed
            x_new = trim.limited(x, step[1:]) if trim.active else x
        else:
            U_lz0 = U_lz0 + options.relaxation * (U_new - U_lz0)
            x_new = trim.step(x, g) if trim.active and not trimmed else x
        if trim.active:
            upper, lower = _apply_trim(trim, upper, lower, x, x_new, options, su, sl)
    raise ConvergenceError(
        f"coaxial iteration did not converge in {options.max_iterations} iterations: last change in r_c/R "
        f"{abs(history['r_c_R'][-1] - history['r_c_R'][-2]) if len(history['r_c_R']) > 1 else float('nan'):.3g}, "
        f"in U_lz0 {U_change:.3g} m/s; torques {history['upper_torque_Nm'][-1]:.6g} / "
        f"{history['lower_torque_Nm'][-1]:.6g} N m, thrust {history['upper_thrust_N'][-1] + history['lower_thrust_N'][-1]:.6g} N")


def _record(h, con, up_field, su, sl, upper, lower):
    h["r_c_R"].append(con.r_c_R)
    h["U_uzadd_m_s"].append(float(np.ravel(up_field(np.zeros(1), np.zeros(1))[0])[0]))
    h["upper_thrust_N"].append(su.thrust), h["lower_thrust_N"].append(sl.thrust)
    h["upper_torque_Nm"].append(su.torque), h["lower_torque_Nm"].append(sl.torque)
    h["upper_collective_deg"].append(math.degrees(upper.collective))
    h["lower_collective_deg"].append(math.degrees(lower.collective))
    h["upper_rpm"].append(upper.rpm), h["lower_rpm"].append(lower.rpm)


def _apply_trim(trim, upper, lower, x, x_new, options, su, sl):
    """Set the new trim variables, refusing a trim that keeps running into its limits."""
    x_b = trim.bounded(x_new)
    trim.stuck = trim.stuck + 1 if np.any(x_b != x_new) else 0
    if trim.stuck >= 8:
        what = options.thrust_key if options.thrust is not None else "trim"
        shown = x_b if trim.by_rpm else np.degrees(x_b)
        unit = " rpm" if trim.by_rpm else " deg"
        raise CaseError(f"coaxial.{what}", "the trim cannot be reached: the trim variables run to their limits ("
                        + ", ".join(f"{m} {v:.4g}{unit}" for m, v in zip(trim.moving, shown))
                        + f"; got thrust {su.thrust + sl.thrust:.5g} N, torques {su.torque:.5g} / {sl.torque:.5g} N m)")
    return trim.apply(upper, lower, x_b)


def place_lower(upper: Rotor, lower: Rotor, spacing: float) -> Rotor:
    """The lower rotor mounted on the upper rotor's axis, `spacing` downstream."""
    axis = np.asarray(upper.mount.axis, float)
    axis = axis / np.linalg.norm(axis)
    return lower.replace(mount=Mount(position=np.asarray(upper.mount.position, float) + spacing * axis, axis=axis))


def coaxial_metrics(c: CoaxialSolution) -> dict:
    """Coefficients of the pair on ONE disk area and tip speed (the upper's, as Harrington and
    Leishman normalise) and the efficiency metrics (METHOD 5):

    eta_c = (CT lambda + CP_u,ideal + CP_l,ideal) / (CT lambda + CP_u + CP_l)   (Leishman & Ananthan),
    FM_coaxial = kappa_int (CT_u^1.5 + CT_l^1.5) / (sqrt(2) CP),  kappa_int = 1.2657 torque-balanced,
    1.2808 otherwise (Leishman & Ananthan's interference-corrected coaxial figure of merit).
    eta_c compares the pair with two isolated ideal rotors (each its own disk); it is not a
    single rotor's FM.
    """
    u = c.upper
    R, omega, rho = u.rotor.radius, u.rotor.omega, u.environment.density
    q = rho * math.pi * R**2 * (omega * R) ** 2
    CT_u, CT_l = u.thrust / q, c.lower.thrust / q
    CP_u, CP_l = u.power / (q * omega * R), c.lower.power / (q * omega * R)
    CT, CP = CT_u + CT_l, CP_u + CP_l
    lam = max(float(u.freestream[2]), 0.0) / (omega * R)
    ideal = ideal_induced_power_coefficient(CT_u, lam) + ideal_induced_power_coefficient(CT_l, lam)
    axial = float(np.hypot(u.freestream[0], u.freestream[1])) == 0.0  # eta_c: hover and axial flight only
    eta_c = (CT * lam + ideal) / (CT * lam + CP) if CP > 0.0 and axial else None
    hover = float(np.linalg.norm(u.freestream)) == 0.0
    kappa = KAPPA_INT["torque" if c.options.trim == "torque" else "none"]
    fm = (kappa * (max(CT_u, 0.0) ** 1.5 + max(CT_l, 0.0) ** 1.5) / (math.sqrt(2.0) * CP)
          if hover and CP > 0.0 and CT_u > 0 and CT_l > 0 else None)
    fm_one_disk = CT**1.5 / (math.sqrt(2.0) * CP) if hover and CP > 0.0 and CT > 0.0 else None
    return {"CT": CT, "CP": CP, "CT_upper": CT_u, "CT_lower": CT_l, "CP_upper": CP_u, "CP_lower": CP_l,
            "thrust_share_upper": u.thrust / (u.thrust + c.lower.thrust),
            "eta_c": eta_c, "FM_coaxial_interference": fm, "kappa_int": kappa, "FM_one_disk": fm_one_disk}
