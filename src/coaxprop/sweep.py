"""Parameter sweeps: full-factorial over any numeric case value, in process or on Dask, written row
by row as they finish, resumable (CONTRACT.md: `coaxprop sweep`; docs/sweeps.md).

A sweep is a base case and axes `KEY=START:STOP:N` (N values from np.linspace). Point p of the
full-factorial product is numbered in C order, the first axis varying slowest. Points are solved
in *blocks* of consecutive indices whose composition depends only on the case and the axes, never
on how the sweep runs (in process or on Dask, straight through or resumed, whatever --chunk), so
every point is computed from the same arrays each time and the CSV is bitwise reproducible.

Two ways to solve a block:
- batched: when the axes are only rotor rpm / collective and flight velocity / inflow angle of a
  case without a coaxial pair or a wing, each rotor's block goes through solver.solve_batch at once;
- per point: otherwise (coaxial pairs, a wingtip propeller, geometry or air keys), each point's case
  is rebuilt from the case file's values, validated (a refused point is a row with converged = 0
  and the reason) and solved as `coaxprop solve` solves it (api.solve_case_objects, or the
  propeller in the wing's tip vortex by wingtip_result.solve_wingtip_rotors).

Rows are written in point order, one write per chunk of blocks, flushed; on a rerun the existing
rows are read back (a torn last line is dropped), checked against this sweep, and only missing
points are computed. Floats are written with repr, so a row read back gives the same numbers.
"""
from __future__ import annotations

import math
import os
import re
import sys
import time
import tomllib
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from .errors import CaseError, ConvergenceError

ROTOR_COLUMNS = ("thrust_N", "torque_Nm", "power_W", "CT", "CP", "CT_prop", "CP_prop", "J", "eta")
TOTAL_COLUMNS = ("total.thrust_N", "total.power_W")
BATCH_ROTOR_KEYS = ("rpm", "collective_deg")
BATCH_FLIGHT_KEYS = ("velocity_m_s", "inflow_angle_deg")
BLOCK_ELEMENTS = 65536  # blade elements per batched block (a few solver chunks; measured fastest)
MAX_BLOCK_POINTS = 4096
MAX_POINTS = 10**9
CHECKED_VALUES = 32  # values of an axis validated up front (all of a short axis, else spread)


# ----------------------------------------------------------------------------------------- axes

@dataclass(frozen=True)
class Axis:
    """One varied value: key as written, its path in the case data, its values."""

    key: str
    path: tuple
    values: np.ndarray


def parse_vary(spec: str) -> tuple[str, np.ndarray]:
    """KEY=START:STOP:N -> (KEY, N values from START to STOP inclusive)."""
    example = "e.g. flight.velocity_m_s=0:20:11"
    if not isinstance(spec, str) or "=" not in spec or not spec.split("=", 1)[0].strip():
        raise CaseError("--vary", f"expected KEY=START:STOP:N, {example} (got {spec!r})")
    key, rest = (s.strip() for s in spec.split("=", 1))
    parts = rest.split(":")
    if len(parts) != 3:
        raise CaseError(f"--vary {key}", f"expected START:STOP:N after '=', {example} (got {rest!r})")
    return key, axis_values(key, *parts)


def axis_values(key, start, stop, n) -> np.ndarray:
    """The N values of an axis, np.linspace(START, STOP, N), refusing bad bounds or counts."""
    bounds = []
    for what, v in (("START", start), ("STOP", stop)):
        try:
            x = float(v)
        except (TypeError, ValueError):
            raise CaseError(f"--vary {key}", f"{what} must be a number (got {v!r})") from None
        if isinstance(v, bool) or not math.isfinite(x):
            raise CaseError(f"--vary {key}", f"{what} must be a finite number (got {v!r})")
        bounds.append(x)
    count = None
    if isinstance(n, str) and re.fullmatch(r"\s*\+?\d+\s*", n):
        count = int(n)
    elif isinstance(n, (int, np.integer)) and not isinstance(n, bool):
        count = int(n)
    elif isinstance(n, float) and n.is_integer():
        count = int(n)
    if count is None:
        raise CaseError(f"--vary {key}", f"N must be a whole number of values, at least 1 (got {n!r})")
    if count < 1:
        raise CaseError(f"--vary {key}", f"N must be at least 1 (got {count})")
    if count > MAX_POINTS:
        raise CaseError(f"--vary {key}", f"N must be at most {MAX_POINTS} (got {count})")
    return np.linspace(bounds[0], bounds[1], count)


def _segments(key: str) -> list:
    """'rotor.a.sections.chord_R[2]' -> ['rotor', 'a', 'sections', 'chord_R', 2]."""
    out = []
    for part in key.split("."):
        name, *indices = part.split("[")
        if not name:
            raise CaseError(f"--vary {key}", "expected a dotted key path such as rotor.NAME.rpm")
        out.append(name)
        for ix in indices:
            if not ix.endswith("]") or not ix[:-1].isdigit():
                raise CaseError(f"--vary {key}", f"expected an index such as chord_R[2] (got {part!r})")
            out.append(int(ix[:-1]))
    return out


def resolve_path(data: dict, key: str) -> tuple:
    """The path of KEY in the case data: `rotor.NAME...` picks the [[rotor]] table named NAME (a
    rotor without a name is rotorK, K its position from 1). Refuses a path through something that
    is not a table or array, or to a value that is not a number; a key absent from the file is
    accepted here and judged by the case parser (a default value, or an unknown key)."""
    seg = _segments(key)
    path = []
    node = data
    if seg[0] == "rotor" and len(seg) > 1 and isinstance(seg[1], str):
        rotors = data.get("rotor")
        names = [r.get("name", f"rotor{i + 1}") if isinstance(r, dict) else None for i, r in enumerate(rotors or [])]
        if seg[1] not in names:
            raise CaseError(f"--vary {key}", f"names no rotor of the case (got {seg[1]!r}; rotors: "
                            f"{', '.join(str(n) for n in names) or 'none'})")
        i = names.index(seg[1])
        path, node, seg = ["rotor", i], rotors[i], seg[2:]
        if not seg:
            raise CaseError(f"--vary {key}", "names a rotor, not one of its values (e.g. rotor.NAME.rpm)")
    for j, s in enumerate(seg):
        last = j == len(seg) - 1
        if isinstance(s, int):
            if not isinstance(node, list) or s >= len(node):
                raise CaseError(f"--vary {key}", f"index [{s}] is outside the array")
            path.append(s)
            node = node[s]
        else:
            if not isinstance(node, dict):
                raise CaseError(f"--vary {key}", f"{s!r} is inside a value that is not a table")
            path.append(s)
            node = node.get(s, _ABSENT)
            if node is _ABSENT:
                if not last and isinstance(seg[j + 1], int):
                    raise CaseError(f"--vary {key}", f"the case has no array {s!r}")
                node = {} if not last else _ABSENT
    if node is not _ABSENT and (isinstance(node, bool) or not isinstance(node, (int, float))):
        shown = repr(node) if len(repr(node)) < 60 else repr(node)[:57] + "..."
        raise CaseError(f"--vary {key}", f"is not a numeric value of the case (got {shown})")
    return tuple(path)


_ABSENT = object()


def with_value(data, path: tuple, value):
    """A copy of the case data with the value at path replaced (containers along the path copied,
    the rest shared)."""
    head, rest = path[0], path[1:]
    new = list(data) if isinstance(data, list) else dict(data or {})
    if rest:
        child = new[head] if (isinstance(new, list) or head in new) else {}
        new[head] = with_value(child, rest, value)
    else:
        new[head] = value
    return new


def point_data(data: dict, axes, values) -> dict:
    for axis, v in zip(axes, values):
        data = with_value(data, axis.path, float(v))
    return data


# ----------------------------------------------------------------------------------------- plan

@dataclass(frozen=True)
class Plan:
    """Everything a worker needs to solve blocks of a sweep (picklable, no file access)."""

    data: dict  # the case data, with geometry files inlined
    base_dir: str
    source: str
    axes: tuple
    batched: bool
    block_points: int
    rotor_names: tuple
    token: str = field(default_factory=lambda: os.urandom(8).hex())

    @property
    def shape(self) -> tuple:
        return tuple(a.values.size for a in self.axes)

    @property
    def n_points(self) -> int:
        return int(np.prod(self.shape, dtype=np.int64))

    @property
    def n_blocks(self) -> int:
        return -(-self.n_points // self.block_points)

    @property
    def columns(self) -> list:
        return sweep_columns([a.key for a in self.axes], self.rotor_names)

    def values_at(self, points) -> list:
        """Each axis's values at the points (an index array)."""
        multi = np.unravel_index(np.asarray(points, dtype=np.int64), self.shape)
        return [a.values[m] for a, m in zip(self.axes, multi)]


def sweep_columns(keys, rotor_names) -> list:
    """The CSV columns (CONTRACT.md), then `point` (the point index), `error` and `warnings`."""
    cols = list(keys) + ["converged"]
    for name in rotor_names:
        cols += [f"{name}.{c}" for c in ROTOR_COLUMNS]
    return cols + list(TOTAL_COLUMNS) + ["point", "error", "warnings"]


def read_case_data(case) -> tuple[dict, str, str]:
    """(data, base_dir, source) of a case file path or a case dict."""
    if isinstance(case, dict):
        return case, os.getcwd(), "<dict>"
    path = os.fspath(case)
    if not os.path.exists(path):
        raise CaseError("case", f"file not found (got {path!r})")
    if os.path.isdir(path):
        raise CaseError("case", f"is a directory, not a case file (got {path!r})")
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise CaseError("case", f"{path} is not valid TOML: {e}") from None
    except OSError as e:
        raise CaseError("case", f"cannot read {path}: {e.strerror}") from None
    return data, os.path.dirname(os.path.abspath(path)), path


def inline_geometry_files(data: dict, base_dir: str) -> dict:
    """The case data with each rotor's geometry_file replaced by the sections it holds, so that
    workers (possibly on other machines) need no file and each point is parsed quickly."""
    from .formats.geometry_files import read_geometry_file, resolve_geometry_path

    rotors = data.get("rotor")
    if not isinstance(rotors, list):
        return data
    new = []
    for i, r in enumerate(rotors):
        if isinstance(r, dict) and isinstance(r.get("geometry_file"), str) and "sections" not in r:
            key = f"rotor.{r.get('name', f'rotor{i + 1}')}.geometry_file"
            full = resolve_geometry_path(r["geometry_file"], base_dir, key)  # "builtin:NAME" or a path
            g = read_geometry_file(full, key)
            kr, kc = ("r_R", "chord_R") if g.units == "r_R" else ("radius_m", "chord_m")
            r = {k: v for k, v in r.items() if k != "geometry_file"}
            r["sections"] = {kr: g.r.tolist(), kc: g.chord.tolist(), "twist_deg": g.twist_deg.tolist()}
        new.append(r)
    return {**data, "rotor": new}


def make_plan(case, vary) -> Plan:
    """Validate the case and the axes and choose how the blocks are solved.

    vary: a mapping KEY -> (START, STOP, N) or "START:STOP:N", or a sequence of "KEY=START:STOP:N".
    Each axis's values are checked on the base case (all of them for a short axis, else the ends
    and values spread between: ranges are intervals, so the batched keys are fully checked)."""
    from .cases import parse_case

    data, base_dir, source = read_case_data(case)
    base = parse_case(data, base_dir=base_dir, source=source)
    data = inline_geometry_files(data, base_dir)
    specs = []
    if isinstance(vary, dict):
        for key, v in vary.items():
            if isinstance(v, str):
                specs.append(parse_vary(f"{key}={v}"))
            elif isinstance(v, (tuple, list)) and len(v) == 3:
                specs.append((str(key), axis_values(str(key), *v)))
            else:
                raise CaseError(f"--vary {key}", f"expected (START, STOP, N) or 'START:STOP:N' (got {v!r})")
    elif isinstance(vary, str):
        specs.append(parse_vary(vary))
    else:
        specs = [parse_vary(s) for s in vary]
    if not specs:
        raise CaseError("--vary", "give at least one KEY=START:STOP:N")
    seen = set()
    axes = []
    for key, values in specs:
        if key in seen:
            raise CaseError(f"--vary {key}", "is given twice")
        seen.add(key)
        axes.append(Axis(key, resolve_path(data, key), values))
    total = math.prod(a.values.size for a in axes)
    if total > MAX_POINTS:
        raise CaseError("--vary", f"the sweep has {total} points; at most {MAX_POINTS}")
    for a in axes:
        check_axis(a, axes, data, base_dir, source)
    # one azimuth position set by hand is refused by solve where the inflow varies around the disk;
    # such points are solved one by one so that they are refused the same way, never batched
    one_azimuth = any(r.azimuths == 1 for r in base.rotors)
    batched = (base.coaxial is None and base.wing is None and not one_azimuth
               and all(batchable(a.path, data) for a in axes))
    names = tuple(r.name for r in base.rotors)
    if batched:
        per_point = max(_elements_per_point(r, base, axes) for r in base.rotors)
        block = int(np.clip(BLOCK_ELEMENTS // per_point, 1, MAX_BLOCK_POINTS))
    else:
        block = 1
    return Plan(data=data, base_dir=base_dir, source=source, axes=tuple(axes), batched=batched,
                block_points=block, rotor_names=names)


def check_axis(a: Axis, axes, data, base_dir, source):
    """Refuse an axis with a value that no point of the sweep can take: each value (all of a short
    axis, else CHECKED_VALUES of them spread from START to STOP: the limits are intervals) is set on
    the case with the other axes at their ends (up to 16 combinations); it must pass the case
    parser with one of them. Points refused only in some combinations are refused rows instead."""
    import itertools

    from .cases import parse_case

    others = [(o.path, sorted({float(o.values[0]), float(o.values[-1])})) for o in axes if o is not a]
    combos = list(itertools.islice(itertools.product(*(v for _, v in others)), 16))
    n = a.values.size
    picks = np.arange(n) if n <= CHECKED_VALUES else np.unique(np.linspace(0, n - 1, CHECKED_VALUES).round().astype(int))
    for v in a.values[picks]:
        first = None
        for combo in combos:
            d = with_value(data, a.path, float(v))
            for (path, _), x in zip(others, combo):
                d = with_value(d, path, x)
            try:
                parse_case(d, base_dir=base_dir, source=source)
                break
            except CaseError as e:
                first = first or e
        else:
            e = first
            msg = e.message if e.key == a.key else f"{e.key}: {e.message} (at {a.key} = {float(v)!r})"
            raise CaseError(f"--vary {a.key}", msg)


def batchable(path: tuple, data: dict) -> bool:
    """A key solve_batch varies: a rotor's rpm or collective, the flight velocity or inflow angle."""
    if len(path) == 3 and path[0] == "rotor" and path[2] in BATCH_ROTOR_KEYS:
        return True
    return len(path) == 2 and path[0] == "flight" and path[1] in BATCH_FLIGHT_KEYS


def _elements_per_point(rotor, case, axes) -> int:
    """Blade elements of one point of this rotor, assuming 36 azimuths unless every point is axial
    (a property of the case and the axes only, so the block size never depends on how it runs)."""
    from .solver import DEFAULT_ASYMMETRIC_AZIMUTHS, choose_azimuth_count, discretise

    blade, r_eval = discretise(rotor)
    if rotor.azimuths is not None:
        n_az = rotor.azimuths
    else:
        varies_angle = any(a.path == ("flight", "inflow_angle_deg") for a in axes)
        n_az = choose_azimuth_count(rotor, case.flight, blade.r, r_eval)
        n_az = DEFAULT_ASYMMETRIC_AZIMUTHS if varies_angle else n_az
    return blade.r.size * n_az


# ------------------------------------------------------------------------------------- solving

@dataclass
class BlockResult:
    """Solved points: indices, numbers (n, 9 per rotor + 2 totals; NaN where empty), converged, errors,
    and the validity warnings of each point (str, joined by WARNING_SEPARATOR; empty where none)."""

    points: np.ndarray
    numbers: np.ndarray
    converged: np.ndarray
    errors: list
    warnings: list


_CASES: dict = {}


def _base_case(plan: Plan):
    case = _CASES.get(plan.token)
    if case is None:
        from .cases import parse_case

        case = parse_case(plan.data, base_dir=plan.base_dir, source=plan.source)
        if len(_CASES) > 8:
            _CASES.clear()
        _CASES[plan.token] = case
    return case


def rotor_metrics(thrust, torque, power, rpm, freestream, radius, density) -> list:
    """The nine CSV numbers of one rotor at many points (arrays; NaN where undefined), with the
    conventions of metrics.py and results.rotor_result. Elementwise only, so a point's numbers do
    not depend on which other points share the arrays."""
    from .metrics import propeller_coefficients, rotorcraft_coefficients

    with np.errstate(invalid="ignore", divide="ignore"):
        omega = rpm * np.pi / 30.0
        CT, _, CP = rotorcraft_coefficients(thrust, torque, power, density, radius, omega)
        vx, vy, vz = freestream[:, 0], freestream[:, 1], freestream[:, 2]
        speed = np.sqrt(vx * vx + vy * vy + vz * vz)
        CT_prop, CP_prop, J = propeller_coefficients(thrust, power, speed, density, radius, omega)
        eta = np.where((vz > 0.0) & (power > 0.0), thrust * vz / power, np.nan)
    return [thrust, torque, power, CT, CP, CT_prop, CP_prop, J, eta]


def solve_block(plan: Plan, block: int) -> BlockResult:
    """Solve the points of one block (the same arrays whoever calls it)."""
    start = block * plan.block_points
    points = np.arange(start, min(start + plan.block_points, plan.n_points), dtype=np.int64)
    values = plan.values_at(points)
    if plan.batched:
        return _solve_batched(plan, points, values)
    return _solve_points(plan, points, values)


WARNING_SEPARATOR = " | "  # between the warnings of one point in the `warnings` cell


def _batch_warnings(rotor, environment, b, warnings: list) -> None:
    """Append each point's validity warnings (the words solve uses, validity.rotor_warnings) to the
    lists warnings[j]; only the points where a rule may fire are worded one by one. Supersonic
    points are refused, not warned (_solve_batched)."""
    from .validity import MACH_REFUSE, may_warn, point_state, rotor_warnings

    n = len(warnings)
    st = {k: np.broadcast_to(v, (n,) + np.shape(v)[1:]) for k, v in b.states.items()}
    fire = may_warn(rotor, environment, st) & np.isfinite(st["thrust"]) & (st["mach_max"] <= MACH_REFUSE)
    for j in np.flatnonzero(fire):
        warnings[j] += rotor_warnings(rotor, environment, point_state(st, j))


def _solve_batched(plan: Plan, points, values) -> BlockResult:
    from .api import MACH_REFUSE, arriving_tip_mach
    from .solver import solve_batch

    case = _base_case(plan)
    n = points.size
    by_path = {a.path: v for a, v in zip(plan.axes, values)}
    velocity = by_path.get(("flight", "velocity_m_s"))
    angle_deg = by_path.get(("flight", "inflow_angle_deg"))
    angle = None if angle_deg is None else np.radians(angle_deg)
    cols, ok = [], np.ones(n, dtype=bool)
    refused = {}  # point index in the block -> the refusal
    warnings = [[] for _ in range(n)]
    total_t, total_p = np.zeros(n), np.zeros(n)
    st = case.flight
    for i, rotor in enumerate(case.rotors):
        rpm = by_path.get(("rotor", i, "rpm"))
        coll_deg = by_path.get(("rotor", i, "collective_deg"))
        kw = dict(velocity=velocity, inflow_angle=angle, rpm=rpm,
                  collective=None if coll_deg is None else np.radians(coll_deg))
        b = solve_batch(rotor, st, case.environment, **{k: v for k, v in kw.items() if v is not None})
        thrust, torque, power, rpm_b = (np.broadcast_to(x, (n,)) for x in (b.thrust, b.torque, b.power, b.rpm))
        v0 = np.broadcast_to(b.freestream, (n, 3))  # the uniform freestream of each point
        cols += rotor_metrics(thrust, torque, power, rpm_b, v0, rotor.radius, case.environment.density)
        ok &= np.broadcast_to(b.converged, (n,))
        _batch_warnings(rotor, case.environment, b, warnings)
        total_t, total_p = total_t + thrust, total_p + power
        mach = arriving_tip_mach(rotor, st, case.environment, hub_velocity=v0, rpm=rpm_b)
        for j in np.flatnonzero(mach > MACH_REFUSE):  # refused as solve refuses them, never numbers
            refused.setdefault(int(j), _supersonic_message(rotor, rpm_b[j], mach[j], case.environment))
        section = np.broadcast_to(b.section_mach_max, (n,))
        for j in np.flatnonzero(section > MACH_REFUSE):  # supersonic after induction (validity.rotor_warnings)
            refused.setdefault(int(j), _supersonic_message(rotor, rpm_b[j], section[j], case.environment,
                                                           "the blade sections' resultant speed"))
    numbers = np.column_stack(cols + [total_t, total_p])
    for j in refused:
        ok[j] = False
    numbers[~ok] = np.nan
    errors = [refused.get(j, "" if c else "not converged: a blade element's root was not found to tolerance")
              for j, c in enumerate(ok)]
    return BlockResult(points, numbers, ok, errors, [WARNING_SEPARATOR.join(w) if c else ""
                                                     for w, c in zip(warnings, ok)])


def _supersonic_message(rotor, rpm, mach, environment, what="the tip speed with the flight speed") -> str:
    """The refusal solve gives for this point's supersonic sections (api.refuse_supersonic_tips,
    validity.rotor_warnings)."""
    from .validity import supersonic_error

    e = supersonic_error(rotor.name, float(rpm), float(mach), what, environment)
    return f"refused: {e.key}: {e.message}"


def _solve_points(plan: Plan, points, values) -> BlockResult:
    from .api import solve_case_objects
    from .cases import parse_case

    width = 9 * len(plan.rotor_names) + 2
    numbers = np.full((points.size, width), np.nan)
    ok = np.zeros(points.size, dtype=bool)
    errors, warnings = [], [""] * points.size
    for j in range(points.size):
        data = point_data(plan.data, plan.axes, [v[j] for v in values])
        try:
            case = parse_case(data, base_dir=plan.base_dir, source=plan.source)
            if case.wing is not None:  # the wingtip propeller in the wing's tip vortex
                from .wingtip_result import wingtip_warnings, solve_wingtip_rotors

                solutions, ws = solve_wingtip_rotors(case)
                said = wingtip_warnings(solutions, ws)
            else:
                solutions, _, said = solve_case_objects(case)
        except CaseError as e:
            errors.append(f"refused: {e.key}: {e.message}")
            continue
        except ConvergenceError as e:
            errors.append(f"not converged: {e.message}")
            continue
        except Exception as e:  # a bug must not end a long sweep; the row says what happened
            errors.append(f"internal error: {type(e).__name__}: {e}")
            continue
        warnings[j] = WARNING_SEPARATOR.join(said)
        row = []
        for s in solutions:
            a = lambda x: np.array([float(x)])
            row += [x[0] for x in rotor_metrics(a(s.thrust), a(s.torque), a(s.power), a(s.rotor.rpm),
                                                np.asarray(s.freestream, dtype=float)[None, :], s.rotor.radius,
                                                s.environment.density)]
        row += [sum(s.thrust for s in solutions), sum(s.power for s in solutions)]
        numbers[j] = row
        ok[j] = True
        errors.append("")
    return BlockResult(points, numbers, ok, errors, warnings)


_MALLOC_TUNED = False


def tune_malloc():
    """Undo what MALLOC_TRIM_THRESHOLD_ does to the solver, once per process (glibc only).

    dask.distributed starts its workers with MALLOC_TRIM_THRESHOLD_=65536 to give memory back to
    the system. Setting it also switches off glibc's dynamic mmap threshold, so every array of
    128 kB or more (the solver's temporaries over a few thousand elements) is mapped and unmapped
    on each allocation: measured 3-5x slower per block in a worker. Raising the mmap and trim
    thresholds (16 MB, 64 MB) brings the worker's speed back to the in-process speed. Only done
    where the variable is set; the numbers do not change."""
    global _MALLOC_TUNED
    if _MALLOC_TUNED or "MALLOC_TRIM_THRESHOLD_" not in os.environ or not sys.platform.startswith("linux"):
        return
    _MALLOC_TUNED = True
    try:
        import ctypes

        libc = ctypes.CDLL("libc.so.6")
        M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3
        libc.mallopt(M_MMAP_THRESHOLD, 16 << 20)
        libc.mallopt(M_TRIM_THRESHOLD, 64 << 20)
    except (OSError, AttributeError):
        pass


def solve_blocks(plan: Plan, blocks) -> BlockResult:
    """Solve several blocks (one Dask task, one write)."""
    tune_malloc()
    parts = [solve_block(plan, b) for b in blocks]
    if len(parts) == 1:
        return parts[0]
    return BlockResult(np.concatenate([p.points for p in parts]), np.concatenate([p.numbers for p in parts]),
                       np.concatenate([p.converged for p in parts]), [e for p in parts for e in p.errors],
                       [w for p in parts for w in p.warnings])


# ----------------------------------------------------------------------------------------- CSV

def csv_field(s: str) -> str:
    """A CSV field (RFC 4180 quoting), on one line."""
    s = s.replace("\r", " ").replace("\n", " ")
    if any(c in s for c in ',"'):
        return '"' + s.replace('"', '""') + '"'
    return s


def header_line(plan: Plan) -> str:
    return ",".join(csv_field(c) for c in plan.columns) + "\n"


def key_cells(plan: Plan, points) -> list[str]:
    """The varied keys' cells of each point, joined: repr of each value."""
    vals = [v.tolist() for v in plan.values_at(points)]
    return [",".join(map(repr, t)) for t in zip(*vals)]


def format_rows(plan: Plan, r: BlockResult, keep=None) -> str:
    """CSV text of the points of r (those where keep is true), floats by repr, empty for NaN."""
    keys = key_cells(plan, r.points)
    out = []
    nums = r.numbers.tolist()
    for j, p in enumerate(r.points.tolist()):
        if keep is not None and not keep[j]:
            continue
        cells = ",".join("" if x != x else repr(x) for x in nums[j])
        out.append(f"{keys[j]},{1 if r.converged[j] else 0},{cells},{p},{csv_field(r.errors[j])},"
                   f"{csv_field(r.warnings[j])}\n")
    return "".join(out)


class ResultsFile:
    """The CSV being written: opened for appending, locked against a second writer, each chunk one
    write; a failed write is undone (the file is cut back to its last complete row)."""

    def __init__(self, path: str, plan: Plan):
        self.path, self.plan = path, plan
        self.done = None  # bool per point, or None when nothing is done yet
        self.fd = None
        try:
            self.fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as e:
            raise CaseError("--out", f"cannot open the results file: {e.strerror} (got {path!r})") from None
        try:
            self._lock()
            self._read_existing()
        except BaseException:
            self.close()
            raise

    def _lock(self):
        try:
            import fcntl
        except ImportError:  # not POSIX: no lock
            return
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise CaseError("--out", f"another sweep is writing this file (got {self.path!r})") from None

    def _read_existing(self):
        import csv

        header = header_line(self.plan)
        hb = header.encode("utf-8")
        size = os.fstat(self.fd).st_size
        good = _last_complete_line_end(self.fd, size)
        head = os.pread(self.fd, min(size, len(hb)), 0)
        # nothing is changed in a file that is not this sweep's
        if (good == 0 and not hb.startswith(head)) or (good > 0 and head != hb):
            first = os.pread(self.fd, min(size, 65536), 0).split(b"\n")[0].decode("utf-8", "replace")
            if first + ",warnings\n" == header:
                raise CaseError("--out", f"{self.path} was written by an earlier coaxprop, before sweeps had a "
                                f"warnings column, and cannot be continued by this one; give another --out")
            raise CaseError("--out", f"{self.path} holds something else than this sweep (its first line "
                            f"differs: {first[:80]!r}); give another --out or remove the file")
        if good < size:
            self._truncate(good)  # a row (or the header) torn by a kill or a full disk
        self.size = good
        if good == 0:
            self._write(header)
            return
        with open(self.path, newline="", encoding="utf-8") as f:
            f.readline()
            plan = self.plan
            cols = plan.columns
            n_keys, ip = len(plan.axes), cols.index("point")
            done = np.zeros(plan.n_points, dtype=bool)
            reader = csv.reader(f)
            batch, lineno = [], 1
            for row in reader:
                lineno += 1
                if len(row) != len(cols):
                    raise CaseError("--out", f"{self.path} line {lineno}: expected {len(cols)} fields (got "
                                    f"{len(row)}); the file is not a sweep's output")
                try:
                    p = int(row[ip])
                except ValueError:
                    p = -1
                if not 0 <= p < plan.n_points:
                    raise CaseError("--out", f"{self.path} line {lineno}: point {row[ip]!r} is not a point of "
                                    f"this sweep ({plan.n_points} points); give another --out")
                batch.append((p, ",".join(row[:n_keys]), lineno))
                if len(batch) >= 65536:
                    self._check_keys(batch, done)
                    batch = []
            self._check_keys(batch, done)
        self.done = done

    def _check_keys(self, batch, done):
        if not batch:
            return
        pts = np.array([b[0] for b in batch], dtype=np.int64)
        expected = key_cells(self.plan, pts)
        for (p, cells, lineno), want in zip(batch, expected):
            if cells != want:
                keys = ",".join(a.key for a in self.plan.axes)
                raise CaseError("--out", f"{self.path} line {lineno}: point {p} has {keys} = {cells}, this sweep "
                                f"has {want}: a different sweep wrote it; give another --out")
        done[pts] = True

    def _truncate(self, size):
        os.ftruncate(self.fd, size)

    def _write(self, text: str):
        data = text.encode("utf-8")
        view = memoryview(data)
        try:
            os.lseek(self.fd, self.size, os.SEEK_SET)
            while view:
                k = os.write(self.fd, view)
                view = view[k:]
        except OSError as e:
            try:
                self._truncate(self.size)
            except OSError:
                pass
            raise CaseError("--out", f"cannot write the results: {e.strerror} (got {self.path!r}); the rows "
                            f"written before are kept, and a rerun with the same --out resumes") from None
        self.size += len(data)

    def write_rows(self, text: str):
        if text:
            self._write(text)

    def close(self):
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None


def _last_complete_line_end(fd, size) -> int:
    """Byte offset just after the file's last newline (0 if none)."""
    pos = size
    step = 65536
    while pos > 0:
        start = max(0, pos - step)
        chunk = os.pread(fd, pos - start, start)
        k = chunk.rfind(b"\n")
        if k >= 0:
            return start + k + 1
        pos = start
    return 0


# -------------------------------------------------------------------------------------- running

class Progress:
    """tqdm on stderr if installed, else a plain counter; nothing unless stderr is a terminal."""

    def __init__(self, total, initial, enabled):
        self.bar = None
        self.enabled = enabled and sys.stderr.isatty()
        self.total, self.count, self.last = total, initial, 0.0
        if not self.enabled:
            return
        try:
            from tqdm import tqdm
        except ImportError:
            return
        self.bar = tqdm(total=total, initial=initial, unit="pt", file=sys.stderr, dynamic_ncols=True,
                        smoothing=0.1, desc="sweep")

    def update(self, n):
        self.count += n
        if self.bar is not None:
            self.bar.update(n)
        elif self.enabled and (time.monotonic() - self.last > 0.2 or self.count == self.total):
            self.last = time.monotonic()
            sys.stderr.write(f"\rsweep: {self.count}/{self.total} points")
            sys.stderr.flush()

    def close(self):
        if self.bar is not None:
            self.bar.close()
        elif self.enabled:
            sys.stderr.write("\n")


def chunk_tasks(plan: Plan, done, chunk_points: int):
    """Lists of blocks to solve, in point order, each about chunk_points points; blocks whose
    points are all done are left out."""
    per = max(1, -(-chunk_points // plan.block_points))
    todo = []
    for b in range(plan.n_blocks):
        if done is not None:
            s = b * plan.block_points
            if done[s:s + plan.block_points].all():
                continue
        todo.append(b)
        if len(todo) == per:
            yield todo
            todo = []
    if todo:
        yield todo


def default_chunk(plan: Plan, dask: bool) -> int:
    if plan.batched:
        return plan.block_points
    return 8 if dask else 1


@dataclass
class SweepRun:
    """What a run did: points in the sweep, computed now, found already written, not converged,
    and computed now with validity warnings."""

    n_points: int
    computed: int = 0
    resumed: int = 0
    failed: int = 0
    warned: int = 0


def run(plan: Plan, sink, done=None, dask=None, chunk=None, progress=False) -> SweepRun:
    """Solve every point not done, calling sink(result, keep) in point order for each chunk."""
    stats = SweepRun(plan.n_points, resumed=0 if done is None else int(done.sum()))
    chunk = default_chunk(plan, dask is not None) if chunk is None else int(chunk)
    if chunk < 1:
        raise CaseError("--chunk", f"must be at least 1 (got {chunk})")
    bar = Progress(plan.n_points, stats.resumed, progress)

    def emit(r: BlockResult):
        keep = None if done is None else ~done[r.points]
        sink(r, keep)
        k = r.points.size if keep is None else int(keep.sum())
        stats.computed += k
        stats.failed += int((~r.converged if keep is None else (~r.converged & keep)).sum())
        stats.warned += sum(1 for j, w in enumerate(r.warnings) if w and (keep is None or keep[j]))
        bar.update(k)

    try:
        tasks = chunk_tasks(plan, done, chunk)
        if dask is None:
            for blocks in tasks:
                emit(solve_blocks(plan, blocks))
        else:
            _run_dask(plan, tasks, dask, emit)
    finally:
        bar.close()
    return stats


def _run_dask(plan: Plan, tasks, dask, emit):
    """Chunks on a dask.distributed cluster: submitted in order with a bounded window, written in
    order as the oldest finishes (so memory stays bounded and the file matches an in-process run)."""
    client, close = _dask_client(dask)
    pending = deque()
    try:
        window = 4 * max(1, sum(client.nthreads().values()))
        plan_f = client.scatter(plan, broadcast=True)
        tasks = iter(tasks)
        while True:
            while len(pending) < window:
                blocks = next(tasks, None)
                if blocks is None:
                    break
                pending.append(client.submit(solve_blocks, plan_f, blocks, pure=False))
            if not pending:
                break
            emit(pending.popleft().result())
    finally:
        for f in pending:
            f.cancel()
        for c in close:
            c.close()


def _dask_client(dask):
    """(client, things to close when done) for 'local', a scheduler address, or a Client."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise CaseError("--dask", "needs dask.distributed: pip install 'coaxprop[dask]'") from None
    if not isinstance(dask, str):
        return dask, ()  # a Client the caller owns
    if dask == "local":
        import logging

        cluster = LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.ERROR)
        client = Client(cluster)
        return client, (client, cluster)
    try:
        client = Client(dask, timeout="10s")
    except (OSError, TimeoutError, ValueError) as e:
        raise CaseError("--dask", f"cannot reach the scheduler: {e} (got {dask!r})") from None
    return client, (client,)


def run_to_file(plan: Plan, out: str, dask=None, chunk=None, progress=False) -> SweepRun:
    """Run the sweep into the CSV file out, resuming from the rows it already holds."""
    f = ResultsFile(out, plan)
    try:
        return run(plan, lambda r, keep: f.write_rows(format_rows(plan, r, keep)), done=f.done,
                   dask=dask, chunk=chunk, progress=progress)
    finally:
        f.close()


# ------------------------------------------------------------------------------------ the table

def read_table(path: str, plan: Plan | None = None) -> dict:
    """A sweep's CSV as a table: {column: NumPy array}, rows in point order (floats: NaN where the
    cell is empty; converged: bool; point: int; error, warnings: str)."""
    import csv

    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        cols = next(reader)
        rows = [r for r in reader if len(r) == len(cols)]
    ip = cols.index("point")
    rows.sort(key=lambda r: int(r[ip]))
    table = {}
    for j, c in enumerate(cols):
        cells = [r[j] for r in rows]
        if c == "converged":
            table[c] = np.array([x == "1" for x in cells], dtype=bool)
        elif c == "point":
            table[c] = np.array([int(x) for x in cells], dtype=np.int64)
        elif c in ("error", "warnings"):
            table[c] = np.array(cells, dtype=object)
        else:
            table[c] = np.array([float(x) if x else np.nan for x in cells])
    return table


def sweep(case, vary, out=None, dask=None, chunk=None, progress=False) -> dict:
    """Full-factorial sweep of a case (Python API of `coaxprop sweep`).

    case: a case file path or a dict with the case file's structure
    vary: {KEY: (START, STOP, N)} (or "START:STOP:N"), KEY a case value's path as on the command
          line, e.g. {"flight.velocity_m_s": (0, 20, 11), "rotor.main.rpm": (4000, 6000, 5)}
    out: a CSV file to write (and resume from, as the CLI does), or None
    dask: None (in process), "local" (a LocalCluster), a scheduler address or a distributed.Client
    chunk: points per task / write (results do not depend on it)

    Returns the table: a dict {column: NumPy array} with the CSV's columns in order, one entry per
    point in point order (NaN where the CSV cell is empty; pandas.DataFrame(table) makes a frame).
    Raises CaseError for a bad case or axis.
    """
    plan = make_plan(case, vary)
    if out is not None:
        run_to_file(plan, os.fspath(out), dask=dask, chunk=chunk, progress=progress)
        return read_table(os.fspath(out))
    n = plan.n_points
    numbers = np.full((n, 9 * len(plan.rotor_names) + 2), np.nan)
    converged = np.zeros(n, dtype=bool)
    errors, warnings = np.empty(n, dtype=object), np.empty(n, dtype=object)

    def keep(r, _):
        numbers[r.points], converged[r.points] = r.numbers, r.converged
        errors[r.points], warnings[r.points] = r.errors, r.warnings

    run(plan, keep, dask=dask, chunk=chunk, progress=progress)
    table = {}
    points = np.arange(n, dtype=np.int64)
    for a, v in zip(plan.axes, plan.values_at(points)):
        table[a.key] = v.astype(float)
    table["converged"] = converged
    for j, c in enumerate(plan.columns[len(plan.axes) + 1:-3]):
        table[c] = numbers[:, j]
    table["point"] = points
    table["error"] = errors
    table["warnings"] = warnings
    return table
