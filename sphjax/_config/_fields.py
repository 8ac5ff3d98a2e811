"""The case file's building blocks: the error type, value converters, checks and the
section base class that validates every field when a section is built."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from typing import Any, ClassVar


class CaseError(ValueError):
    """An invalid case: the message names the key, the offending value and what is allowed."""


def _fail(key: str, value: Any, rule: str) -> CaseError:
    """``key = value: rule``, e.g. ``tank.dp = -0.01: must be > 0 [m]``."""
    return CaseError(f"{key} = {value!r}: {rule}")


def _bad(key: str, value: Any, expected: str) -> CaseError:
    """A wrong type: ``key = value (type): expected ...``."""
    return CaseError(f"{key} = {value!r} ({type(value).__name__}): expected {expected}")


def _to_float(key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _bad(key, value, "a number")
    if not math.isfinite(value):
        raise _bad(key, value, "a finite number")
    return float(value)


def _to_int(key: str, value: Any) -> int:
    if isinstance(value, float) and value.is_integer():
        return int(value)
    if isinstance(value, bool) or not isinstance(value, int):
        raise _bad(key, value, "an integer")
    return value


def _to_int_or_auto(key: str, value: Any) -> int | str:
    if value == "auto":
        return value
    if isinstance(value, str):
        raise _bad(key, value, "'auto' or an integer")
    return _to_int(key, value)


def _to_bool(key: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise _bad(key, value, "true or false")
    return value


def _to_str(key: str, value: Any) -> str:
    if not isinstance(value, str):
        raise _bad(key, value, "a string")
    return value


def _to_floats(key: str, value: Any) -> tuple[float, ...]:
    if not isinstance(value, list | tuple):
        raise _bad(key, value, "a list of numbers")
    return tuple(_to_float(f"{key}[{i}]", v) for i, v in enumerate(value))


def _to_points(key: str, value: Any) -> tuple[tuple[float, float], ...]:
    if not isinstance(value, list | tuple):
        raise _bad(key, value, "a list of [x, z] pairs")
    points = []
    for i, p in enumerate(value):
        ok = isinstance(p, list | tuple) and len(p) == 2
        if not ok or any(isinstance(c, bool) or not isinstance(c, int | float) for c in p):
            raise _bad(f"{key}[{i}]", p, "an [x, z] pair of numbers")
        x, z = (_to_float(f"{key}[{i}]", c) for c in p)
        points.append((x, z))
    return tuple(points)


_COERCE: dict[str, Callable[[str, Any], Any]] = {
    "float": _to_float,
    "int": _to_int,
    "int_or_auto": _to_int_or_auto,
    "bool": _to_bool,
    "str": _to_str,
    "floats": _to_floats,
    "points": _to_points,
}


@dataclasses.dataclass(frozen=True)
class _Check:
    """A constraint on a coerced value: ``test(value)`` is true when allowed, ``text`` says what."""

    test: Callable[[Any], bool]
    text: str


def _interval(
    lo: float | None = None,
    hi: float | None = None,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
) -> _Check:
    """Closed (default) or open bounds; ``None`` means unbounded on that side."""

    def test(v: float) -> bool:
        above = lo is None or (v > lo if lo_open else v >= lo)
        below = hi is None or (v < hi if hi_open else v <= hi)
        return above and below

    if hi is None:
        text = f"{'>' if lo_open else '>='} {lo:g}"
    elif lo is None:
        text = f"{'<' if hi_open else '<='} {hi:g}"
    else:
        text = f"in {'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"
    return _Check(test, text)


def _one_of(*choices: str) -> _Check:
    return _Check(lambda v: v in choices, "one of " + ", ".join(repr(c) for c in choices))


class _Registered:
    """Like ``_one_of``, but the names are those of ``registry`` when a value is checked, so an
    option registered after this module was imported is accepted (and listed)."""

    def __init__(self, registry: Mapping[str, Any]):
        self._registry = registry

    def test(self, v: Any) -> bool:
        return v in self._registry

    @property
    def text(self) -> str:
        return "one of " + ", ".join(repr(c) for c in self._registry)


def _auto_or(check: _Check) -> _Check:
    return _Check(lambda v: v == "auto" or check.test(v), f"'auto' or an integer {check.text}")


_POSITIVE = _interval(0.0, lo_open=True)
_NON_NEGATIVE = _interval(0.0)
_FRACTION = _interval(0.0, 1.0)


def _field(
    kind: str, default: Any = dataclasses.MISSING, check: _Check | None = None, unit: str = ""
) -> Any:
    """A dataclass field whose metadata drives coercion (``kind``) and validation (``check``)."""
    return dataclasses.field(default=default, metadata={"kind": kind, "check": check, "unit": unit})


def _unit(unit: str) -> str:
    return f" [{unit}]" if unit else ""


class _Section:
    """Mixin of the section dataclasses: coerces and checks every field from its metadata."""

    SECTION: ClassVar[str]

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            key, value = f"{self.SECTION}.{f.name}", getattr(self, f.name)
            if value is None and f.default is None:
                continue  # optional field left unset
            value = _COERCE[f.metadata["kind"]](key, value)
            check: _Check | None = f.metadata["check"]
            if check is not None and not check.test(value):
                raise _fail(key, value, f"must be {check.text}{_unit(f.metadata['unit'])}")
            object.__setattr__(self, f.name, value)
        self._validate()

    def _validate(self) -> None:
        """Cross-field rules of the section (overridden where needed)."""

    @classmethod
    def _keys(cls) -> list[str]:
        return [f.name for f in dataclasses.fields(cls)]  # type: ignore[arg-type]

    @classmethod
    def _required(cls) -> list[str]:
        fields = dataclasses.fields(cls)  # type: ignore[arg-type]
        return [f.name for f in fields if f.default is dataclasses.MISSING]

    @classmethod
    def _from_table(cls, table: Any) -> Any:
        if not isinstance(table, Mapping):
            raise CaseError(
                f"[{cls.SECTION}] = {table!r} ({type(table).__name__}): expected a table"
            )
        allowed = cls._keys()
        for key in table:
            if key not in allowed:
                raise CaseError(
                    f"unknown key '{cls.SECTION}.{key}'; "
                    f"allowed keys in [{cls.SECTION}]: {', '.join(allowed)}"
                )
        missing = [k for k in cls._required() if k not in table]
        if missing:
            raise CaseError(
                f"missing key '{cls.SECTION}.{missing[0]}'; "
                f"required keys in [{cls.SECTION}]: {', '.join(cls._required())}"
            )
        return cls(**table)

    def _to_dict(self) -> dict[str, Any]:
        return {k: _plain(getattr(self, k)) for k in self._keys()}


def _plain(value: Any) -> Any:
    """Tuples (nested) to lists, for JSON/TOML-like output."""
    return [_plain(v) for v in value] if isinstance(value, tuple) else value


def _whole_spacings(extent: float, dp: float) -> bool:
    """Whether ``extent`` [m] is a whole number (>= 1) of spacings ``dp`` [m] (1e-6 relative)."""
    n = round(extent / dp)
    return n >= 1 and abs(n * dp - extent) <= 1e-6 * extent
