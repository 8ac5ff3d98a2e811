"""WCSPH physics: constants, equation of state, pair machinery, pair terms, rates, filters.

One concept per module: ``constants`` (``SPHConstants``, the time step), ``eos`` (Tait),
``pairs`` (column table, gathered neighbour data, blocked pair sums), ``terms`` (one function
per pair term, read by the rates and by the reverse-mode rule of ``sphjax._adjoint``),
``rates``, ``filters`` (Shepard), ``hydrostatic`` (Fourtakas et al. 2019), and apart from
the physics ``execution`` (how the pair sums run on a platform).
"""

from .constants import SPHConstants, constants_from_case, stable_time_step
from .eos import pressure, sound_speed, specific_elastic_energy
from .execution import AUTO_BLOCK, Execution, default_execution, resolve_pair_block
from .filters import shepard_filter
from .hydrostatic import make_hydrostatic_density
from .pairs import _blocked, _Pairs, _table
from .rates import DIV_SURFACE, DIV_VICINITY, compute_rates, rate_columns
from .terms import pair_acceleration

__all__ = [
    "AUTO_BLOCK",
    "DIV_SURFACE",
    "DIV_VICINITY",
    "Execution",
    "SPHConstants",
    "_Pairs",
    "_blocked",
    "_table",
    "compute_rates",
    "constants_from_case",
    "default_execution",
    "make_hydrostatic_density",
    "pair_acceleration",
    "pressure",
    "rate_columns",
    "resolve_pair_block",
    "shepard_filter",
    "sound_speed",
    "specific_elastic_energy",
    "stable_time_step",
]
