"""The ``[wavemaker]`` section: paddle kind, signal and its envelope."""

from __future__ import annotations

import dataclasses
from typing import ClassVar

from sphjax._theory import GRAVITY, piston_stroke
from sphjax._wavemaker.waves import SPECTRUM_NAMES, WAVES

from ._fields import (
    _NON_NEGATIVE,
    _POSITIVE,
    CaseError,
    _fail,
    _field,
    _interval,
    _one_of,
    _Registered,
    _Section,
)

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

        waves: the wave type, one of ``sphjax.WAVES`` (default "regular": the keys above).
            "irregular": a random-phase sea of ``spectrum`` ("jonswap" or
            "pierson_moskowitz"), ``hs`` [m] (Hm0), ``tp`` [s], ``gamma`` (JONSWAP's, default
            3.3), ``seed``, ``n_components`` (default: the fewest whose record does not repeat
            within run.t_end), the band ``f_min`` / ``f_max`` [Hz] (default 0.5/tp, 3/tp) and
            ``ramp_periods`` (the start-up ramp, in peak periods). "focused": a NewWave group
            of the spectrum keys with linear ``crest`` [m] at ``focus_x`` [m] at
            ``focus_time`` [s] (no ramp). "solitary": Goring's piston for a wave of ``height``
            [m] (piston only, no ramp). "file": the displacement record ``motion_file`` (CSV:
            a header row, time [s], displacement [m]; relative to the case file).
            Keys a wave type does not use are errors (``sphjax._wavemaker.waves``).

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
    waves: str = _field("str", "regular", _Registered(WAVES))
    spectrum: str | None = _field("str", None, _one_of(*SPECTRUM_NAMES))
    hs: float | None = _field("float", None, _POSITIVE, "m")
    tp: float | None = _field("float", None, _POSITIVE, "s")
    gamma: float | None = _field("float", None, _interval(1.0), "-")
    seed: int | None = _field("int", None, _interval(0))
    n_components: int | None = _field("int", None, _interval(1))
    f_min: float | None = _field("float", None, _POSITIVE, "Hz")
    f_max: float | None = _field("float", None, _POSITIVE, "Hz")
    crest: float | None = _field("float", None, _POSITIVE, "m")
    focus_x: float | None = _field("float", None, unit="m")
    focus_time: float | None = _field("float", None, _POSITIVE, "s")
    motion_file: str | None = _field("str", None)

    ENVELOPE_KEYS: ClassVar[tuple[str, ...]] = ("max_stroke", "min_period", "max_period")

    # Keys every wave type may use; the others belong to the wave types (``WaveType.keys``).
    COMMON_KEYS: ClassVar[tuple[str, ...]] = ("kind", "waves", "paddle_height")

    def _validate(self) -> None:
        wave = WAVES[self.waves]
        defaults = {f.name: f.default for f in dataclasses.fields(self)}
        if self.waves != "regular":
            if self.kind == "none":
                rule = "not allowed when wavemaker.kind = 'none' (a still tank makes no waves)"
                raise _fail("wavemaker.waves", self.waves, rule)
            allowed = self.COMMON_KEYS + tuple(wave.keys)
            for f in dataclasses.fields(self):
                if f.name not in allowed and getattr(self, f.name) != f.default:
                    rule = (
                        f"not used when wavemaker.waves = {self.waves!r} (its keys: "
                        f"{', '.join(wave.keys)})"
                    )
                    raise _fail(f"wavemaker.{f.name}", getattr(self, f.name), rule)
            for key in wave.required:
                if getattr(self, key) is None:
                    rule = f"required when wavemaker.waves = {self.waves!r}"
                    raise _fail(f"wavemaker.{key}", None, rule)
            wave.check_section(self)
            return
        for key in wave.foreign_keys():
            if getattr(self, key) != defaults[key]:
                rule = (
                    f"not used when wavemaker.waves = 'regular' (it belongs to "
                    f"{', '.join(repr(n) for n in WAVES if key in WAVES[n].keys)})"
                )
                raise _fail(f"wavemaker.{key}", getattr(self, key), rule)
        if self.kind == "none":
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
        stroke for the target height and period (gravity g [m/s^2]); 0.0 for kind "none".
        Regular waves only: None for the other wave types (their motion has no one stroke)."""
        if self.waves != "regular":
            return None
        if self.kind == "none":
            return 0.0
        if self.stroke is not None:
            return self.stroke
        return float(piston_stroke(self.height, self.period, depth, g))
