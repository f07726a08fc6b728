"""Reading a case table field by field, so every bad value is refused with its key path.

Each accessor checks type, finiteness and range and raises CaseError("a.b.c", "... (got VALUE)").
`Table.finish()` refuses keys nobody asked for, so a typo is never silently ignored.
"""
from __future__ import annotations

import difflib
import math
from typing import Any, overload

import numpy as np

from coaxprop.errors import CaseError

MISSING = object()


def show(value: Any) -> str:
    """A short, readable rendering of a bad value for an error message."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 64:
        return f"an integer of about {int(value.bit_length() * 0.30103) + 1} digits"
    text = repr(value) if isinstance(value, str) else str(value)
    if isinstance(value, (list, tuple)) and len(value) > 8:
        text = "[" + ", ".join(str(v) for v in value[:8]) + f", ... ({len(value)} values)]"
    return text if len(text) <= 120 else text[:117] + "..."


def is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


class Table:
    """A TOML table being read; path is its key path ('rotor.upper')."""

    def __init__(self, data: Any, path: str):
        if not isinstance(data, dict):
            raise CaseError(path, f"must be a table (got {show(data)})")
        self.data, self.path = data, path
        self.used: set[str] = set()

    def key(self, name: str) -> str:
        return f"{self.path}.{name}" if self.path else name

    def has(self, name: str) -> bool:
        return name in self.data

    def raw(self, name: str, default=MISSING):
        self.used.add(name)
        if name not in self.data:
            if default is MISSING:
                self.refuse_near_miss(name)
                raise CaseError(self.key(name), "is required but missing")
            return default
        return self.data[name]

    def number(self, name, default=MISSING, *, gt=None, ge=None, lt=None, le=None) -> float:
        v = self.raw(name, default)
        if v is default and default is not MISSING:
            return v
        if type(v) is float and math.isfinite(v) and (gt is None or v > gt) and (ge is None or v >= ge) \
                and (lt is None or v < lt) and (le is None or v <= le):
            return v  # what number_problem returns for a finite float within the bounds, without its calls
        x, problem = number_problem(v, gt=gt, ge=ge, lt=lt, le=le)
        if problem:
            raise CaseError(self.key(name), problem)  # the key path is built only for the error
        return x

    def integer(self, name, default=MISSING, *, ge=None, le=None) -> int:
        v = self.raw(name, default)
        if v is default and default is not MISSING:
            return v
        if type(v) is int and (ge is None or v >= ge) and (le is None or v <= le):
            return v  # a whole number within the bounds, as below, without building the key path
        k = self.key(name)
        whole = isinstance(v, int) or (isinstance(v, float) and math.isfinite(v) and v == int(v))
        if isinstance(v, bool) or not whole:
            raise CaseError(k, f"must be a whole number (got {show(v)})")
        v = int(v)
        if ge is not None and v < ge:
            raise CaseError(k, f"must be at least {ge} (got {show(v)})")
        if le is not None and v > le:
            raise CaseError(k, f"must be at most {le} (got {show(v)})")
        return v

    def string(self, name, default=MISSING, choices=None) -> str:
        v = self.raw(name, default)
        if v is default and default is not MISSING:
            return v
        if not isinstance(v, str):
            raise CaseError(self.key(name), f"must be a string (got {show(v)})")
        if choices is not None and v not in choices:
            raise CaseError(self.key(name), f"must be one of {', '.join(repr(c) for c in choices)} (got {show(v)})")
        return v

    def boolean(self, name, default=MISSING) -> bool:
        v = self.raw(name, default)
        if not isinstance(v, bool):
            raise CaseError(self.key(name), f"must be true or false (got {show(v)})")
        return v

    def vector(self, name, default=MISSING, n=3) -> np.ndarray:
        v = self.raw(name, default)
        if v is default and default is not MISSING:
            return v
        a = check_array(self.key(name), v)
        if a.size != n:
            raise CaseError(self.key(name), f"must have {n} components (got {a.size})")
        return a

    def array(self, name, default=MISSING, min_length=1) -> np.ndarray:
        v = self.raw(name, default)
        if v is default and default is not MISSING:
            return v
        a = check_array(self.key(name), v)
        if a.size < min_length:
            raise CaseError(self.key(name), f"needs at least {min_length} values (got {a.size})")
        return a

    @overload
    def table(self, name: str) -> Table: ...

    @overload
    def table(self, name: str, default: None) -> Table | None: ...

    def table(self, name, default=MISSING):
        """The sub-table `name` (required), or default (None) where it is not given."""
        v = self.raw(name, default)
        if v is default and default is not MISSING:
            return v
        return Table(v, self.key(name))

    def refuse_near_miss(self, name: str) -> None:
        """Before a required key is reported missing: a key of this table that nobody asked for and
        that is spelt like it (difflib's ratio >= 0.75) is a misspelling of it; say so instead."""
        unknown = [k for k in self.data if k not in self.used and isinstance(k, str)]
        close = difflib.get_close_matches(name, unknown, n=1, cutoff=0.75)
        if close:
            raise CaseError(self.key(close[0]), f"unknown key; did you mean {name!r}?")

    def finish(self, known: tuple[str, ...] = ()):
        """Refuse the first key nobody asked for, suggesting the nearest key asked for (or in known)."""
        unknown = [k for k in self.data if k not in self.used]
        if unknown:
            valid = sorted(set(self.used) | set(known))
            close = difflib.get_close_matches(str(unknown[0]), valid, n=1, cutoff=0.6)
            hint = f"did you mean {close[0]!r}?" if close else "check the spelling; see docs/interface.md"
            raise CaseError(self.key(unknown[0]), f"unknown key; {hint}")


def check_number(key, v, *, gt=None, ge=None, lt=None, le=None) -> float:
    """float(v) for a finite number (not a boolean) within the bounds; CaseError(key) otherwise."""
    x, problem = number_problem(v, gt=gt, ge=ge, lt=lt, le=le)
    if problem:
        raise CaseError(key, problem)
    return x


def number_problem(v, *, gt=None, ge=None, lt=None, le=None) -> tuple[float, str | None]:
    """(float(v), None) for a finite number (not a boolean) within the bounds, else (nan, what is
    wrong with it, as check_number words it)."""
    if not is_number(v):
        return math.nan, f"must be a number (got {show(v)})"
    try:
        v = float(v)
    except OverflowError:  # an integer too large for a float (TOML integers are unbounded in tomllib)
        return math.nan, f"must be a finite number (got {show(v)})"
    if not math.isfinite(v):
        return math.nan, f"must be a finite number (got {v})"
    if gt is not None and not v > gt:
        return math.nan, f"must be greater than {gt:g} (got {v:g})"
    if ge is not None and not v >= ge:
        return math.nan, f"must be at least {ge:g} (got {v:g})"
    if lt is not None and not v < lt:
        return math.nan, f"must be less than {lt:g} (got {v:g})"
    if le is not None and not v <= le:
        return math.nan, f"must be at most {le:g} (got {v:g})"
    return v, None


def check_array(key, v) -> np.ndarray:
    """A list of finite numbers (not booleans) as a float array; CaseError naming the first bad
    element otherwise. A list of Python floats alone is checked at once by its sum (finite only if
    every element is; an overflowing sum of finite values goes the long way) and converted; any
    other list is read element by element, with the same result."""
    if not isinstance(v, (list, tuple)):
        raise CaseError(key, f"must be an array of numbers (got {show(v)})")
    if set(map(type, v)) == {float} and math.isfinite(sum(v)):  # a finite sum: every element finite
        return np.array(v, dtype=float)
    for i, x in enumerate(v):
        if not is_number(x):
            raise CaseError(f"{key}[{i}]", f"must be a number (got {show(x)})")
        if not math.isfinite(_float(f"{key}[{i}]", x)):
            raise CaseError(f"{key}[{i}]", f"must be a finite number (got {x})")
    return np.asarray([float(x) for x in v], dtype=float)


def _float(key, v) -> float:
    """float(v), refusing an integer too large for a float (TOML integers are unbounded in tomllib)."""
    try:
        return float(v)
    except OverflowError:
        raise CaseError(key, f"must be a finite number (got {show(v)})") from None
