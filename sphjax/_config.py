"""Case configuration: typed, validated, frozen dataclasses read from a TOML case file.

A case file has a top-level ``name`` and the sections ``[tank]``, ``[wavemaker]``, ``[gauges]``,
``[probes]``, ``[run]`` and ``[solver]``; only ``[tank]`` and ``[run]`` are required, and a
missing ``[wavemaker]`` means ``kind = "none"`` (a still tank)::

    name = "flume"
    [tank]
    length = 10.0
    depth = 0.5
    dp = 0.02
    [wavemaker]
    period = 1.5
    height = 0.05
    [gauges]
    x = [2.0, 4.0]
    [run]
    t_end = 20.0
    output_dt = 0.05

Coordinates: x [m] from the paddle rest position, z [m] up from the still-water level (the bed
is at z = -depth). Every value is checked when its dataclass is built; errors are
:class:`CaseError` and name the full key (``section.key``), the value and what is allowed.
Ints are accepted for floats, integral floats for ints, and bools only for bools.
"""

from __future__ import annotations

import dataclasses
import json
import math
import tomllib
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, ClassVar

from sphjax._boundary import BOUNDARY_SCHEMES
from sphjax._geometry import bed_elevation
from sphjax._integrator import INTEGRATORS
from sphjax._kernel import KERNELS, get_kernel
from sphjax._theory import GRAVITY, madsen_second_order, piston_stroke
from sphjax._timestep import TIME_STEPS
from sphjax._wavemaker import EXCURSION_TERMS, paddle_excursion

__all__ = [
    "Case",
    "CaseError",
    "Gauges",
    "Probes",
    "Run",
    "Solver",
    "Tank",
    "Wavemaker",
    "load_case",
    "parse_set_arguments",
]


class CaseError(ValueError):
    """An invalid case: the message names the key, the offending value and what is allowed."""


# --------------------------------------------------------------------------- value checks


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


# --------------------------------------------------------------------------- sections


@dataclasses.dataclass(frozen=True)
class Tank(_Section):
    """Numerical wave tank geometry.

    Attributes:
        length: paddle rest position (x = 0) to the end wall [m], > 0.
        depth: still-water depth [m], > 0.
        dp: initial particle spacing [m], > 0 and <= depth / 4; depth (and fluid_length, if
            given) must be whole numbers of dp.
        beach_start: x where a sloping beach starts [m], 0 < beach_start < length; None = no beach.
        beach_slope: beach slope, rise over run [-], in (0, 1]; given together with beach_start.
        boundary_layers: layers of boundary particles in walls and bed [-], 2..4.
        wall_height: wall top above the still-water level [m], > 0; None means = depth.
        fluid_length: length of the initial body of water from the paddle [m], in
            (0, length]; None = the whole tank. A shorter column with ``wavemaker.kind = "none"``
            is a dam break (the water is released at t = 0 onto a dry bed).
    """

    SECTION: ClassVar[str] = "tank"
    length: float = _field("float", check=_POSITIVE, unit="m")
    depth: float = _field("float", check=_POSITIVE, unit="m")
    dp: float = _field("float", check=_POSITIVE, unit="m")
    beach_start: float | None = _field("float", None, _POSITIVE, "m")
    beach_slope: float | None = _field("float", None, _interval(0.0, 1.0, lo_open=True))
    boundary_layers: int = _field("int", 2, _interval(2, 4))
    wall_height: float | None = _field("float", None, _POSITIVE, "m")
    fluid_length: float | None = _field("float", None, _POSITIVE, "m")

    @property
    def wall_top(self) -> float:
        """Height of the walls above the still-water level [m] (wall_height, or depth)."""
        return self.depth if self.wall_height is None else self.wall_height

    def _validate(self) -> None:
        if self.dp > self.depth / 4:
            raise _fail("tank.dp", self.dp, f"must be <= tank.depth / 4 = {self.depth / 4:g} [m]")
        # The fluid lattice (spacing dp) must fill the depth, and a water column its width.
        for key, extent in (("depth", self.depth), ("fluid_length", self.fluid_length)):
            if extent is not None and not _whole_spacings(extent, self.dp):
                rule = (
                    f"tank.{key} / tank.dp = {extent:g} / {self.dp:g} = {extent / self.dp:.6g} "
                    f"must be a whole number of particle spacings (the fluid lattice fills "
                    f"tank.{key} exactly)"
                )
                if key == "depth":
                    raise _fail("tank.dp", self.dp, rule)
                raise _fail("tank.fluid_length", self.fluid_length, rule)
        if (self.beach_start is None) != (self.beach_slope is None):
            given, other = ("start", "slope") if self.beach_slope is None else ("slope", "start")
            raise _fail(
                f"tank.beach_{given}",
                getattr(self, f"beach_{given}"),
                f"given without tank.beach_{other}; "
                "a beach needs both tank.beach_start and tank.beach_slope",
            )
        if self.fluid_length is not None and self.fluid_length > self.length:
            rule = f"must be in (0, tank.length = {self.length:g}] [m]"
            raise _fail("tank.fluid_length", self.fluid_length, rule)
        if self.beach_start is not None and self.beach_start >= self.length:
            rule = f"must be in (0, tank.length = {self.length:g}) [m]"
            raise _fail("tank.beach_start", self.beach_start, rule)


def _whole_spacings(extent: float, dp: float) -> bool:
    """Whether ``extent`` [m] is a whole number (>= 1) of spacings ``dp`` [m] (1e-6 relative)."""
    n = round(extent / dp)
    return n >= 1 and abs(n * dp - extent) <= 1e-6 * extent


# Entries that ``Case.to_dict(resolved=True)`` derives from the wavemaker's keys.
RESOLVED_WAVEMAKER_KEYS = ("resolved_stroke", "resolved_second_order_amplitude")


@dataclasses.dataclass(frozen=True)
class Wavemaker(_Section):
    """Wavemaker at the left end of the tank (x = 0 at rest).

    Attributes:
        kind: "piston" (regular waves, sinusoidal paddle motion) or "none" (fixed wall).
        period: wave period T [s], > 0; required for "piston".
        height: target wave height H [m], > 0; the stroke follows from linear (Biesel) theory.
        stroke: full piston stroke S0 [m], > 0. For "piston" give exactly one of height/stroke.
        phase: phase of the paddle motion [rad].
        ramp_periods: length of the start-up ramp of the motion [periods], >= 0.
        order: 1 (first-order motion, the thesis's) or 2 (Madsen's (1971) second-order
            correction added, which cancels the free second harmonic; ``sphjax.PaddleLaw``).
        paddle_height: paddle top above the bed [m], > tank depth; None = depth + tank.wall_top.
        max_stroke: the largest full stroke [m] any run of this case may use (>= the case's
            stroke; None = the case's stroke). With min_period and max_period it states the
            paddle's envelope, which sizes the tank behind the paddle and the time step: a
            sweep or calibration of the case must fit in it, and its members then equal
            stand-alone runs of the case with their parameters (the layout is the case's).
        min_period: the shortest period [s] any run of this case may use (<= period; None =
            period): the paddle's largest speed, (S0/2 + 2 |e2|) 2 pi / min_period.
        max_period: the longest period [s] (>= period; None = period); it sizes the room for
            Madsen's term with order = 2 (which grows with the period in shallow water) and
            bounds a sweep's periods for that order only.

    For kind "none", period, height, stroke, a non-zero phase and a non-default ramp_periods or
    order, and the envelope keys, are errors rather than silently ignored.
    """

    SECTION: ClassVar[str] = "wavemaker"
    kind: str = _field("str", "piston", _one_of("piston", "none"))
    period: float | None = _field("float", None, _POSITIVE, "s")
    height: float | None = _field("float", None, _POSITIVE, "m")
    stroke: float | None = _field("float", None, _POSITIVE, "m")
    phase: float = _field("float", 0.0, unit="rad")
    ramp_periods: float = _field("float", 2.0, _NON_NEGATIVE)
    order: int = _field("int", 1, _interval(1, 2))
    paddle_height: float | None = _field("float", None, _POSITIVE, "m")
    max_stroke: float | None = _field("float", None, _POSITIVE, "m")
    min_period: float | None = _field("float", None, _POSITIVE, "s")
    max_period: float | None = _field("float", None, _POSITIVE, "s")

    ENVELOPE_KEYS: ClassVar[tuple[str, ...]] = ("max_stroke", "min_period", "max_period")

    def _validate(self) -> None:
        if self.kind == "none":
            defaults = {f.name: f.default for f in dataclasses.fields(self)}
            keys = ("period", "height", "stroke", "phase", "ramp_periods", "order")
            for key in keys + self.ENVELOPE_KEYS:
                if getattr(self, key) != defaults[key]:
                    rule = "not allowed when wavemaker.kind = 'none'"
                    raise _fail(f"wavemaker.{key}", getattr(self, key), rule)
            return
        if self.period is None:
            rule = f"required (> 0 [s]) when wavemaker.kind = {self.kind!r}"
            raise _fail("wavemaker.period", None, rule)
        if (self.height is None) == (self.stroke is None):
            raise CaseError(
                f"wavemaker.height = {self.height!r}, wavemaker.stroke = {self.stroke!r}: "
                f"give exactly one of wavemaker.height, wavemaker.stroke "
                f"when wavemaker.kind = {self.kind!r}"
            )
        if self.min_period is not None and self.min_period > self.period:
            rule = f"must be <= wavemaker.period = {self.period:g} [s]"
            raise _fail("wavemaker.min_period", self.min_period, rule)
        if self.max_period is not None and self.max_period < self.period:
            rule = f"must be >= wavemaker.period = {self.period:g} [s]"
            raise _fail("wavemaker.max_period", self.max_period, rule)

    def envelope_stroke(self, depth: float, g: float = GRAVITY) -> float:
        """The largest full stroke [m] of the case's envelope: ``max_stroke``, else the
        resolved stroke (``resolved_stroke``)."""
        return self.resolved_stroke(depth, g) if self.max_stroke is None else self.max_stroke

    def envelope_periods(self) -> tuple[float, float]:
        """(min_period, max_period) [s] of the case's envelope (each default: period)."""
        period = 1.0 if self.period is None else self.period
        lo = period if self.min_period is None else self.min_period
        return lo, period if self.max_period is None else self.max_period

    def resolved_stroke(self, depth: float, g: float = GRAVITY) -> float:
        """Full stroke S0 [m] for still-water depth [m]: the given stroke, else the inverse Biesel
        stroke for the target height and period (gravity g [m/s^2]); 0.0 for kind "none"."""
        if self.kind == "none":
            return 0.0
        if self.stroke is not None:
            return self.stroke
        return float(piston_stroke(self.height, self.period, depth, g))


@dataclasses.dataclass(frozen=True)
class Gauges(_Section):
    """Free-surface gauges.

    Attributes:
        x: gauge positions [m], each in [0, tank.length].
    """

    SECTION: ClassVar[str] = "gauges"
    x: tuple[float, ...] = _field("floats", (), unit="m")


@dataclasses.dataclass(frozen=True)
class Probes(_Section):
    """Velocity and pressure probes.

    Attributes:
        points: probe positions (x, z) [m], x in [0, tank.length], z in [-depth, tank.wall_top]
            and at least dp/2 above the bed (flat or beach).
    """

    SECTION: ClassVar[str] = "probes"
    points: tuple[tuple[float, float], ...] = _field("points", (), unit="m")


@dataclasses.dataclass(frozen=True)
class Run(_Section):
    """Run control.

    Attributes:
        t_end: simulated time [s], > 0, a whole number of output_dt.
        output_dt: interval of gauge/probe output [s], in (0, t_end].
        snapshot_dt: interval of particle snapshots [s], a whole number (>= 1) of output_dt;
            None = no snapshots.
        progress: show a progress bar.
        chunk_steps: time steps per jitted chunk between host-side checks [-], >= 1.
    """

    SECTION: ClassVar[str] = "run"
    t_end: float = _field("float", check=_POSITIVE, unit="s")
    output_dt: float = _field("float", check=_POSITIVE, unit="s")
    snapshot_dt: float | None = _field("float", None, _POSITIVE, "s")
    progress: bool = _field("bool", True)
    chunk_steps: int = _field("int", 2000, _interval(1))

    def _validate(self) -> None:
        if self.output_dt > self.t_end:
            rule = f"must be <= run.t_end = {self.t_end:g} [s]"
            raise _fail("run.output_dt", self.output_dt, rule)
        if self.snapshot_dt is not None and self.snapshot_dt < self.output_dt:
            rule = f"must be >= run.output_dt = {self.output_dt:g} [s]"
            raise _fail("run.snapshot_dt", self.snapshot_dt, rule)
        # Records are taken every output_dt: the run ends on one, and snapshots fall on them.
        for key in ("t_end", "snapshot_dt"):
            value = getattr(self, key)
            if value is not None and not _whole_spacings(value, self.output_dt):
                ratio = value / self.output_dt
                rule = (
                    f"must be a whole number of run.output_dt = {self.output_dt:g} [s] "
                    f"(it is {ratio:.6g} of them; nearest: {round(ratio) * self.output_dt:g} s)"
                )
                raise _fail(f"run.{key}", value, rule)


@dataclasses.dataclass(frozen=True)
class Solver(_Section):
    """Weakly-compressible SPH solver settings (all optional).

    Attributes:
        kernel: smoothing kernel, a name in ``sphjax.KERNELS``: "wendland" (Wendland C2),
            "wendland_c4" (Wendland C4), "cubic" (cubic spline), "quadratic" (Johnson et al.
            1996), all with support 2h, or "gaussian" (truncated at 3h); see ``sphjax._kernel``.
        h_factor: smoothing length over particle spacing h / dp [-], in [1, 2.5]. Default 1.6:
            at H/dp = 2 waves lose ~3 % of their height per wavelength, against ~10 % at 1.3.
        sound_speed_coefficient: c0 = coefficient * sqrt(g * depth) [-], in [3, 100].
        cfl: Courant number of the time step [-], in (0, 0.5].
        integrator: time step, "symplectic" (SPHysics/DualSPHysics, two rate evaluations per
            step, second order) or "verlet" (DualSPHysics' Verlet: one evaluation per step,
            about twice as fast, with an Euler step every ``verlet_euler_every`` steps);
            the values are the names in ``sphjax._integrator.INTEGRATORS``.
        verlet_euler_every: steps between the Verlet scheme's Euler steps [-], >= 1
            (DualSPHysics' ``VerletSteps``, default 40); used by "verlet" only.
        time_step: "fixed" (equal steps from the bound at rest) or "variable" (each step
            from the Monaghan & Kos 1999 criteria of the flow, SPHysics' variable step:
            forward runs with the symplectic integrator only); the values are the names in
            ``sphjax._timestep.TIME_STEPS``.
        artificial_viscosity: Monaghan alpha [-], >= 0.
        laminar_viscosity: kinematic viscosity [m^2/s], >= 0.
        density_diffusion: delta-SPH coefficient delta [-], in [0, 1]; 0 = off.
        shepard_every: apply the Shepard density filter every n steps [-], >= 0; 0 = off.
        xsph: XSPH epsilon [-], in [0, 1]; 0 = off.
        shifting: particle-shifting coefficient A [-], in [0, 10]; 0 = off. Fluid particles
            drift by -A h |v| grad C per unit time (Fickian shifting, Lind et al. 2012, as in
            DualSPHysics, which uses A = 2), only along the free surface near it and not at
            all at it; see ``sphjax._physics``.
        dtype: floating-point type of the state, "float32" or "float64".
        neighbor_skin: Verlet skin of the neighbour list as a fraction of h [-], in [0, 2].
        neighbor_capacity: capacity multiplier of the neighbour list [-], > 0 (< 1 forces
            re-allocation).
        pair_block: particles per block of the pair sums [-]: "auto" (on a CPU about 16k
            pair slots per block, so that a block's neighbour data stays in cache: 256 at the
            default h = 1.6 dp; 0 on a GPU), 0 (all particles at once) or a block size >= 1.
            Results do not depend on it beyond round-off.
        row_devices: local JAX devices the pair sums of one run are split over, by particle
            rows [-]: "auto" (every local device on a CPU, where sphjax declares one CPU
            device per core, for runs of at least 2,000 particles; else 1, and 1 on a GPU;
            see ``sphjax._parallel``) or a count from 1 to the local device count. Sweeps
            that shard their members over several devices use 1.
            Results do not depend on it beyond round-off.
        rho0: reference density [kg/m^3], > 0.
        gravity: gravitational acceleration [m/s^2], > 0.
        gamma: exponent of the Tait equation of state [-], >= 1.
        max_density_deviation: blow-up threshold on |rho / rho0 - 1| [-], in (0, 1].
        max_escaped_fraction: blow-up threshold on the fraction of fluid particles that
            have left the domain (they are parked, out of the flow) [-], in [0, 1].
        boundary: how wall and paddle particles get their density, "dynamic" (the dynamic
            boundary particles of SPHysics/DualSPHysics, Crespo et al. 2007: continuity) or
            "adami" (Adami, Hu & Adams 2012: the pressure of the fluid around them, with the
            hydrostatic and paddle-acceleration correction) or "repulsive" (Monaghan & Kos
            1999: a force normal to the wall from its first layer); the values are the names
            in ``sphjax._boundary.BOUNDARY_SCHEMES``.
    """

    SECTION: ClassVar[str] = "solver"
    kernel: str = _field("str", "wendland", _Registered(KERNELS))
    h_factor: float = _field("float", 1.6, _interval(1.0, 2.5))
    sound_speed_coefficient: float = _field("float", 10.0, _interval(3.0, 100.0))
    cfl: float = _field("float", 0.2, _interval(0.0, 0.5, lo_open=True))
    integrator: str = _field("str", "symplectic", _one_of(*INTEGRATORS))
    verlet_euler_every: int = _field("int", 40, _interval(1))
    time_step: str = _field("str", "fixed", _Registered(TIME_STEPS))
    artificial_viscosity: float = _field("float", 0.01, _NON_NEGATIVE)
    laminar_viscosity: float = _field("float", 0.0, _NON_NEGATIVE, "m^2/s")
    density_diffusion: float = _field("float", 0.1, _FRACTION)
    shepard_every: int = _field("int", 0, _interval(0))
    xsph: float = _field("float", 0.0, _FRACTION)
    shifting: float = _field("float", 0.0, _interval(0.0, 10.0))
    dtype: str = _field("str", "float32", _one_of("float32", "float64"))
    neighbor_skin: float = _field("float", 0.3, _interval(0.0, 2.0))
    neighbor_capacity: float = _field("float", 1.25, _POSITIVE)
    pair_block: int | str = _field("int_or_auto", "auto", _auto_or(_interval(0)))
    row_devices: int | str = _field("int_or_auto", "auto", _auto_or(_interval(1)))
    rho0: float = _field("float", 1000.0, _POSITIVE, "kg/m^3")
    gravity: float = _field("float", GRAVITY, _POSITIVE, "m/s^2")
    gamma: float = _field("float", 7.0, _interval(1.0))
    max_density_deviation: float = _field("float", 0.3, _interval(0.0, 1.0, lo_open=True))
    max_escaped_fraction: float = _field("float", 0.01, _FRACTION)
    boundary: str = _field("str", "dynamic", _one_of(*BOUNDARY_SCHEMES))

    def _validate(self) -> None:
        allowed = TIME_STEPS[self.time_step].integrators
        if allowed is not None and self.integrator not in allowed:
            names = ", ".join(repr(a) for a in allowed)
            rule = f"needs solver.integrator in {names}, not {self.integrator!r}"
            raise _fail("solver.time_step", self.time_step, rule)


# --------------------------------------------------------------------------- case


@dataclasses.dataclass(frozen=True, kw_only=True)
class Case:
    """A complete, validated case.

    Attributes:
        name: case name (non-empty string).
        tank, wavemaker, gauges, probes, run, solver: the sections; a case built in Python
            without a wavemaker gets kind "none".

    Cross-section rules: gauges lie in [0, tank.length]; probes have x in [0, tank.length] and z
    in [-tank.depth, tank.wall_top]; a given wavemaker.paddle_height exceeds tank.depth; the
    paddle excursion S0 / 2 (plus |e2| with wavemaker.order = 2) is below tank.length.
    """

    name: str = "case"
    tank: Tank
    wavemaker: Wavemaker = Wavemaker(kind="none")
    gauges: Gauges = Gauges()
    probes: Probes = Probes()
    run: Run
    solver: Solver = Solver()

    SECTIONS: ClassVar[dict[str, type[_Section]]] = {
        "tank": Tank,
        "wavemaker": Wavemaker,
        "gauges": Gauges,
        "probes": Probes,
        "run": Run,
        "solver": Solver,
    }
    REQUIRED: ClassVar[tuple[str, ...]] = ("tank", "run")

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise CaseError(
                f"name = {self.name!r} ({type(self.name).__name__}): expected a non-empty string"
            )
        for section, cls in self.SECTIONS.items():
            if not isinstance(getattr(self, section), cls):
                raise _bad(section, getattr(self, section), f"a {cls.__name__}")
        tank, depth, wavemaker = self.tank, self.tank.depth, self.wavemaker
        in_tank = f"in [0, tank.length = {tank.length:g}] [m]"
        for i, x in enumerate(self.gauges.x):
            if not 0.0 <= x <= tank.length:
                raise _fail(f"gauges.x[{i}]", x, f"must be {in_tank}")
        for i, (x, z) in enumerate(self.probes.points):
            if not 0.0 <= x <= tank.length:
                raise _fail(f"probes.points[{i}]", (x, z), f"x must be {in_tank}")
            if not -depth <= z <= tank.wall_top:
                bounds = f"[{-depth:g}, {tank.wall_top:g}] [m]"
                rule = f"z must be in [-tank.depth, tank.wall_top] = {bounds}"
                raise _fail(f"probes.points[{i}]", (x, z), rule)
            # Half a spacing above the bed at least: on the bed's face the wall fills half
            # the kernel, the fluid sum sits at the dry threshold and the probe flickers.
            bed = float(bed_elevation(x, depth, tank.beach_start, tank.beach_slope))
            lowest = bed + 0.5 * tank.dp
            if z < lowest - 1e-12:
                rule = (
                    f"z must be at least half a particle spacing above the bed there "
                    f"(bed at z = {bed:g} m, so z >= {lowest:g} m): on the bed a probe is "
                    "half in the wall and reads as dry"
                )
                raise _fail(f"probes.points[{i}]", (x, z), rule)
        if wavemaker.paddle_height is not None and wavemaker.paddle_height <= depth:
            rule = f"must be > tank.depth = {depth:g} [m] (the paddle must pierce the surface)"
            raise _fail("wavemaker.paddle_height", wavemaker.paddle_height, rule)
        scheme = BOUNDARY_SCHEMES[self.solver.boundary].from_case(self.solver)
        need, why = scheme.min_layers(self.solver.h_factor, get_kernel(self.solver.kernel))
        if tank.boundary_layers < need:
            rule = (
                f"solver.boundary = {scheme.name!r} needs >= {need} layers at solver.h_factor "
                f"= {self.solver.h_factor:g}, {why}"
            )
            raise _fail("tank.boundary_layers", tank.boundary_layers, rule)
        g = self.solver.gravity
        stroke = wavemaker.resolved_stroke(depth, g)
        if wavemaker.max_stroke is not None and wavemaker.max_stroke < stroke:
            rule = f"must be >= the case's stroke {stroke:g} [m]"
            raise _fail("wavemaker.max_stroke", wavemaker.max_stroke, rule)
        excursion = float(paddle_excursion(stroke, wavemaker.period, depth, wavemaker.order, g))
        what = EXCURSION_TERMS[wavemaker.order]
        if not math.isfinite(excursion) or excursion >= tank.length:
            key = "stroke" if wavemaker.stroke is not None else "height"
            rule = (
                f"the paddle excursion {what} = {excursion:g} m must be < tank.length "
                f"= {tank.length:g} [m]"
            )
            raise _fail(f"wavemaker.{key}", getattr(wavemaker, key), rule)
        # The envelope's excursion (largest stroke, and Madsen's term over its periods).
        envelope_stroke = wavemaker.envelope_stroke(depth, g)
        lo, hi = wavemaker.envelope_periods()
        excursion = float(
            max(paddle_excursion(envelope_stroke, p, depth, wavemaker.order, g) for p in (lo, hi))
        )
        if not math.isfinite(excursion) or excursion >= tank.length:
            stated = [k for k in Wavemaker.ENVELOPE_KEYS if getattr(wavemaker, k) is not None]
            key = stated[0]  # the case's own excursion passed above: some key widened it
            rule = (
                f"the paddle excursion {what} = {excursion:g} m must be < tank.length "
                f"= {tank.length:g} [m]"
            )
            raise _fail(f"wavemaker.{key}", getattr(wavemaker, key), rule)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str | None = None) -> Case:
        """Build a case from a nested mapping (a parsed TOML file, or :meth:`to_dict` output).

        Missing optional sections take their defaults; a missing ``wavemaker`` means kind
        "none". ``source`` (e.g. the file path) prefixes every error message.
        """
        try:
            return cls._from_dict(data)
        except CaseError as error:
            if source is None:
                raise
            raise CaseError(f"{source}: {error}") from None

    @classmethod
    def _from_dict(cls, data: Mapping[str, Any]) -> Case:
        if not isinstance(data, Mapping):
            raise CaseError(f"case = {data!r} ({type(data).__name__}): expected a table")
        allowed = ["name", *cls.SECTIONS]
        for key in data:
            if key not in allowed:
                raise CaseError(f"unknown section [{key}]; allowed sections: {', '.join(allowed)}")
        for key in cls.REQUIRED:
            if key not in data:
                raise CaseError(
                    f"missing section [{key}]; required sections: {', '.join(cls.REQUIRED)}"
                )
        kwargs: dict[str, Any] = {
            k: c._from_table(data[k]) for k, c in cls.SECTIONS.items() if k in data
        }
        if "name" in data:
            kwargs["name"] = data["name"]
        return cls(**kwargs)

    def to_dict(self, resolved: bool = True) -> dict[str, Any]:
        """Every field, defaults included, as plain dicts/lists (None for unset options).

        With ``resolved``, ``wavemaker.resolved_stroke`` [m] is added, and with
        ``wavemaker.order = 2`` also ``wavemaker.resolved_second_order_amplitude`` (Madsen's
        e2 [m]); use ``resolved=False`` for a mapping that :meth:`from_dict` accepts back.
        """
        out: dict[str, Any] = {"name": self.name}
        out.update({k: getattr(self, k)._to_dict() for k in self.SECTIONS})
        if resolved:
            wm, depth, g = self.wavemaker, self.tank.depth, self.solver.gravity
            stroke = wm.resolved_stroke(depth, g)
            out["wavemaker"]["resolved_stroke"] = stroke
            if wm.order == 2:
                e2 = float(madsen_second_order(stroke, wm.period, depth, g))
                out["wavemaker"]["resolved_second_order_amplitude"] = e2
        return out

    @classmethod
    def from_resolved(cls, data: Mapping[str, Any]) -> Case:
        """The case of a :meth:`to_dict` (``resolved=True``) mapping, such as the
        ``configuration`` stored in a run's Dataset: the derived entries are dropped and the
        rest validated as by :meth:`from_dict` (keys added since take their defaults)."""
        data = {k: dict(v) if isinstance(v, Mapping) else v for k, v in data.items()}
        for key in RESOLVED_WAVEMAKER_KEYS:
            data.get("wavemaker", {}).pop(key, None)
        return cls.from_dict(data)

    def to_json(self, resolved: bool = True, indent: int | None = 2) -> str:
        """:meth:`to_dict` as a JSON string."""
        return json.dumps(self.to_dict(resolved=resolved), indent=indent)

    def with_overrides(self, overrides: Mapping[str, Any]) -> Case:
        """A re-validated copy with ``overrides`` applied, flat (``{"tank.dp": 0.02}``) or nested
        (``{"tank": {"dp": 0.02}}``); an override value None removes the key, so that its
        default applies (None for an optional one)."""
        return Case.from_dict(_merge(self.to_dict(resolved=False), overrides))


def _merge(data: Mapping[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    """``data`` (a case mapping) with flat or nested ``overrides`` applied; does not mutate."""
    out = {k: dict(v) if isinstance(v, Mapping) else v for k, v in data.items()}
    for key, value in overrides.items():
        if not isinstance(key, str):
            raise CaseError(f"override key {key!r}: expected a string 'section.key'")
        section, dot, field = key.partition(".")
        if dot and not (section and field):
            raise CaseError(f"override key {key!r}: expected the form section.key")
        if dot or isinstance(value, Mapping):
            updates = {field: value} if dot else dict(value)
            current = out.get(section)
            merged = {**current, **updates} if isinstance(current, Mapping) else updates
            out[section] = {k: v for k, v in merged.items() if v is not None}
        else:
            out[key] = value
    return out


def load_case(path: str | Path, overrides: Mapping[str, Any] | None = None) -> Case:
    """Read and validate a TOML case file.

    ``overrides`` (flat ``{"tank.dp": 0.02}`` or nested ``{"tank": {"dp": 0.02}}``) act as edits
    of the file's contents before validation. Errors are prefixed with the path.
    """
    try:
        text = Path(path).read_bytes().decode()
    except FileNotFoundError:
        raise CaseError(f"{path}: no such case file") from None
    except (OSError, UnicodeDecodeError) as error:
        raise CaseError(f"{path}: cannot read the case file: {error}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise CaseError(f"{path}: invalid TOML: {error}") from None
    if overrides:
        try:
            data = _merge(data, overrides)
        except CaseError as error:
            raise CaseError(f"{path}: {error}") from None
    return Case.from_dict(data, source=str(path))


def parse_set_arguments(items: Sequence[str]) -> dict[str, object]:
    """Parse CLI ``--set section.key=value`` items into flat overrides.

    Each value is read as a TOML value (``0.02``, ``true``, ``[1.0, 2.0]``, ``'cubic'``), and
    taken as a plain string when that fails (``cubic``). A bare ``null`` (TOML has none)
    removes the key, as an override of None does in Python, so that its default applies:
    ``wavemaker.stroke=null`` lets ``wavemaker.height`` replace it.
    """
    out: dict[str, object] = {}
    for item in items:
        key, eq, value = item.partition("=")
        section, dot, field = key.strip().partition(".")
        if not (eq and dot and section and field):
            raise CaseError(
                f"invalid --set item {item!r}: expected the form section.key=value "
                "(e.g. tank.dp=0.02)"
            )
        if value.strip() == "null":
            out[key.strip()] = None
            continue
        try:
            out[key.strip()] = tomllib.loads("v = " + value)["v"]
        except tomllib.TOMLDecodeError:
            out[key.strip()] = value.strip()
    return out
