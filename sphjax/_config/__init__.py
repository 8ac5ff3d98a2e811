"""Case configuration: typed, validated, frozen dataclasses read from a TOML case file.

A case file has a top-level ``name`` and the sections ``[tank]``, ``[wavemaker]``, ``[gauges]``,
``[probes]``, ``[run]``, ``[solver]`` and ``[damping]``; only ``[tank]`` and ``[run]`` are
required, a missing ``[wavemaker]`` means ``kind = "none"`` (a still tank) and a missing
``[damping]`` no damping zone (the end wall reflects)::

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

from ._fields import CaseError
from .case import Case, load_case, parse_set_arguments
from .damping import Damping
from .gauges import Gauges, Probes
from .run import Run
from .solver import Solver
from .tank import Tank
from .wavemaker import RESOLVED_WAVEMAKER_KEYS, Wavemaker

__all__ = [
    "RESOLVED_WAVEMAKER_KEYS",
    "Case",
    "CaseError",
    "Damping",
    "Gauges",
    "Probes",
    "Run",
    "Solver",
    "Tank",
    "Wavemaker",
    "load_case",
    "parse_set_arguments",
]
