"""Dynamic boundary particles (Crespo, Gomez-Gesteira & Dalrymple 2007; SPHysics, DualSPHysics).

A boundary particle's density evolves by the continuity equation like a fluid particle's and
is kept at or above rho0 (``FlumeModel.impose``), so a wall never pulls on the fluid; it
pushes through the pressure term of the momentum equation.
"""

from __future__ import annotations

import dataclasses

from ._base import BoundaryScheme, register


@register
@dataclasses.dataclass(frozen=True)
class Dynamic(BoundaryScheme):
    """Dynamic boundary particles: every hook of the base."""

    name = "dynamic"


DYNAMIC = Dynamic()

__all__ = ["DYNAMIC", "Dynamic"]
