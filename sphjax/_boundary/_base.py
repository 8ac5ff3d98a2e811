"""The wall boundary scheme: how boundary particles act on the fluid.

Walls, bed, beach and paddle are layers of boundary particles whose positions and velocities
are prescribed (``sphjax._model.FlumeModel.impose``). A scheme decides what they do at each
rate evaluation: which density they carry, whether they are neighbours in the SPH pair sums,
and any extra force they exert. Schemes are frozen, hashable dataclasses (they ride in
``SPHConstants``, a static jit argument) registered by name in ``BOUNDARY_SCHEMES``, which is
the list of values ``solver.boundary`` accepts.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

BOUNDARY_SCHEMES: dict[str, type[BoundaryScheme]] = {}


def register(cls: type[BoundaryScheme]) -> type[BoundaryScheme]:
    """Class decorator: make ``cls`` selectable as ``solver.boundary = cls.name``."""
    if cls.name in BOUNDARY_SCHEMES:
        raise ValueError(f"boundary scheme {cls.name!r} is already registered")
    BOUNDARY_SCHEMES[cls.name] = cls
    return cls


@dataclasses.dataclass(frozen=True)
class BoundaryScheme:
    """Base of the wall boundary schemes (every hook defaults to the dynamic boundary's).

    name: the ``solver.boundary`` value. integrates_density: boundary densities evolve by the
    continuity equation (else their rate is zeroed: the scheme sets or ignores them).
    walls_in_sums: boundary particles are neighbours of the fluid in the pair sums
    (continuity, momentum, Shepard filter).
    """

    name: ClassVar[str] = ""
    integrates_density: ClassVar[bool] = True
    walls_in_sums: ClassVar[bool] = True

    @classmethod
    def from_case(cls, solver) -> BoundaryScheme:
        """The scheme for a validated ``[solver]`` section."""
        return cls()

    def min_layers(self, h_factor: float, kernel) -> tuple[int, str]:
        """(fewest boundary layers [-], why) at h = ``h_factor`` dp with ``kernel``
        (``sphjax._kernel.Kernel``); checked by the config."""
        return 1, "one layer carries the wall"

    def setup(self, layout, const, dtype) -> Any:
        """Per-layout arrays the hooks need (NumPy in, JAX out), or None."""
        return None

    def pair_active(self, active, is_fluid):
        """The ``active`` mask the pair sums see: without the walls unless ``walls_in_sums``."""
        return active if self.walls_in_sums else active & is_fluid

    def wall_density(self, model, data, position, density, nbrs, active, params, t):
        """Densities (N,) [kg/m^3] for this rate evaluation at time t [s] (identity)."""
        return density

    def force(self, model, data, position, velocity, density, nbrs, active, params, t):
        """Extra acceleration (N, 2) [m/s^2] of the fluid from the walls, or None."""
        return None


__all__ = ["BOUNDARY_SCHEMES", "BoundaryScheme", "register"]
