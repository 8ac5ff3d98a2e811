"""Wall boundary schemes, one module per option, registered in ``BOUNDARY_SCHEMES``.

``solver.boundary`` names one: "dynamic" (``dynamic.Dynamic``), "adami" (``adami.Adami``),
"repulsive" (``repulsive.Repulsive``).
"""

from ._base import BOUNDARY_SCHEMES, BoundaryScheme, register
from .adami import Adami, adami_wall_density
from .dynamic import DYNAMIC, Dynamic
from .repulsive import Repulsive

__all__ = [
    "BOUNDARY_SCHEMES",
    "DYNAMIC",
    "Adami",
    "BoundaryScheme",
    "Dynamic",
    "Repulsive",
    "adami_wall_density",
    "register",
]
