"""The ``[gauges]`` and ``[probes]`` sections: where records are taken."""

from __future__ import annotations

import dataclasses
from typing import ClassVar

from ._fields import (
    _field,
    _Section,
)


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
