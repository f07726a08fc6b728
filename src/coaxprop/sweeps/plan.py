"""A sweep's plan: the case data with geometry files inlined, the axes checked on the base case, the
CSV columns, and how points are grouped into blocks (batched or one by one)."""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from coaxprop.case.formats.geometry_files import read_geometry_file, resolve_geometry_path
from coaxprop.case.parse import parse_case, read_case_data
from coaxprop.core.solver import DEFAULT_ASYMMETRIC_AZIMUTHS, choose_azimuth_count, discretise
from coaxprop.errors import CaseError
from coaxprop.sweeps.axes import (
    MAX_POINTS,
    Axis,
    axis_values,
    listed_values,
    parse_vary,
    resolve_path,
    with_value,
)

ROTOR_COLUMNS = ("thrust_N", "torque_Nm", "power_W", "CT", "CP", "CT_prop", "CP_prop", "J", "eta")


TOTAL_COLUMNS = ("total.thrust_N", "total.power_W")
STATE_COLUMNS = ("rpm", "collective_deg")  # each rotor as solved (after any trim), after the totals


BATCH_ROTOR_KEYS = ("rpm", "collective_deg")


BATCH_FLIGHT_KEYS = ("velocity_m_s", "inflow_angle_deg")


BLOCK_ELEMENTS = 65536  # blade elements per batched block (a few solver chunks; measured fastest)


MAX_BLOCK_POINTS = 4096


CHECKED_VALUES = 32  # values of an axis validated up front (all of a short axis, else spread)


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
    """The CSV columns (docs/interface.md): the varied keys, converged, each rotor's loads and
    coefficients, the totals, each rotor's rpm and collective as solved (a trim sets them), then
    `point` (the point index), `error` and `warnings`."""
    cols = list(keys) + ["converged"]
    for name in rotor_names:
        cols += [f"{name}.{c}" for c in ROTOR_COLUMNS]
    cols += list(TOTAL_COLUMNS)
    for name in rotor_names:
        cols += [f"{name}.{c}" for c in STATE_COLUMNS]
    return cols + ["point", "error", "warnings"]


def inline_geometry_files(data: dict, base_dir: str) -> dict:
    """The case data with each rotor's geometry_file replaced by the sections it holds, so that
    workers (possibly on other machines) need no file and each point is parsed quickly."""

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

    vary: a mapping KEY -> (START, STOP, N), a list of values, one number or the command line's text
    ("START:STOP:N", "a,b,c", "v"); or a sequence of "KEY=START:STOP:N" (or "KEY=a,b,c", "KEY=v").
    Each axis's values are checked on the base case (all of them for a short axis, else the ends
    and values spread between: ranges are intervals, so the batched keys are fully checked)."""

    data, base_dir, source = read_case_data(case)
    base = parse_case(data, base_dir=base_dir, source=source)
    data = inline_geometry_files(data, base_dir)
    specs = []
    if isinstance(vary, dict):
        specs = [axis_spec(str(key), v) for key, v in vary.items()]
    elif isinstance(vary, str):
        specs.append(parse_vary(vary))
    else:
        specs = [parse_vary(s) for s in vary]
    if not specs:
        raise CaseError("--vary", "give at least one KEY=START:STOP:N, KEY=a,b,c or KEY=v")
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
    refuse_trimmed_axes(axes, base)
    for a in axes:
        check_axis(a, axes, data, base_dir, source)
    # one azimuth position set by hand is refused by solve where the inflow varies around the disk;
    # such points are solved one by one so that they are refused the same way, never batched
    one_azimuth = any(r.azimuths == 1 for r in base.rotors)
    # a trimmed rotor is solved by its trim (case/solve.py), point by point, never batched with it ignored;
    # a rotor in its vortex wake by the wake's own solver
    batched = (base.coaxial is None and base.wing is None and not one_azimuth and not base.trims
               and not base.vortex and all(batchable(a.path, data) for a in axes))
    names = tuple(r.name for r in base.rotors)
    if batched:
        per_point = max(_elements_per_point(r, base, axes) for r in base.rotors)
        block = int(np.clip(BLOCK_ELEMENTS // per_point, 1, MAX_BLOCK_POINTS))
    else:
        block = 1
    return Plan(data=data, base_dir=base_dir, source=source, axes=tuple(axes), batched=batched,
                block_points=block, rotor_names=names)


def refuse_trimmed_axes(axes, base) -> None:
    """Refuse an axis on the rpm (or collective) of a rotor whose trim sets it, naming both keys."""
    trims = dict(base.trims)
    for a in axes:
        if len(a.path) == 3 and a.path[0] == "rotor" and isinstance(a.path[1], int):
            name = base.rotors[a.path[1]].name
            t = trims.get(name)
            if t is not None and a.path[2] == {"rpm": "rpm", "collective": "collective_deg"}[t.by]:
                raise CaseError(f"--vary {a.key}", f"rotor.{name}.trim sets it (by = {t.by!r}, to "
                                f"{t.key} = {t.value:g}): vary {t.key} instead, or remove the trim")


def axis_spec(key: str, v) -> tuple[str, np.ndarray]:
    """(KEY, values) of one entry of the Python vary mapping: a tuple (START, STOP, N), a list or
    1-D array of values, one number, or the command line's text after '='."""
    if isinstance(v, str):
        return parse_vary(f"{key}={v}")
    if isinstance(v, tuple):
        if len(v) != 3:
            raise CaseError(f"--vary {key}", f"a tuple is (START, STOP, N); give a list for values one by one "
                            f"(got {v!r})")
        return key, axis_values(key, *v)
    if isinstance(v, np.ndarray) and v.ndim == 1:
        return key, listed_values(key, v.tolist())
    if isinstance(v, list):
        return key, listed_values(key, v)
    if isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool):
        return key, listed_values(key, [v])
    raise CaseError(f"--vary {key}", f"expected (START, STOP, N), a list of values, a number or 'START:STOP:N' "
                    f"(got {v!r})")


def check_axis(a: Axis, axes, data, base_dir, source):
    """Refuse an axis with a value that no point of the sweep can take: each value (all of a short
    axis, else CHECKED_VALUES of them spread from its least to its greatest: the limits are
    intervals) is set on the case with the other axes at their ends, least and greatest (up to 16
    combinations); it must pass the case parser with one of them. Points refused only in some
    combinations are refused rows instead."""
    import itertools

    others = [(o.path, sorted({float(o.values.min()), float(o.values.max())})) for o in axes if o is not a]
    combos = list(itertools.islice(itertools.product(*(v for _, v in others)), 16))
    n = a.values.size
    # a long axis is checked at values spread over its sorted values (its ends included): a list
    # given value by value need not be in order
    values = a.values if n <= CHECKED_VALUES else np.sort(a.values)
    picks = (np.arange(n) if n <= CHECKED_VALUES
             else np.unique(np.linspace(0, n - 1, CHECKED_VALUES).round().astype(int)))
    for v in values[picks]:
        first: CaseError | None = None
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
            assert first is not None  # every combination was refused
            msg = (first.message if first.key == a.key
                   else f"{first.key}: {first.message} (at {a.key} = {float(v)!r})")
            raise CaseError(f"--vary {a.key}", msg)


def batchable(path: tuple, data: dict) -> bool:
    """A key solve_batch varies: a rotor's rpm or collective, the flight velocity or inflow angle."""
    if len(path) == 3 and path[0] == "rotor" and path[2] in BATCH_ROTOR_KEYS:
        return True
    return len(path) == 2 and path[0] == "flight" and path[1] in BATCH_FLIGHT_KEYS


def _elements_per_point(rotor, case, axes) -> int:
    """Blade elements of one point of this rotor, assuming 36 azimuths unless every point is axial
    (a property of the case and the axes only, so the block size never depends on how it runs)."""

    blade, _ = discretise(rotor)
    if rotor.azimuths is not None:
        n_az = rotor.azimuths
    else:
        varies_angle = any(a.path == ("flight", "inflow_angle_deg") for a in axes)
        n_az = choose_azimuth_count(rotor, case.flight)
        n_az = DEFAULT_ASYMMETRIC_AZIMUTHS if varies_angle else n_az
    return blade.r.size * n_az
