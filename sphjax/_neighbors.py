"""The one place sphjax talks to jax-md: cell-list neighbour lists (imported lazily).

jax-md takes seconds to import, so it is imported on first use only. Positions are shifted by
the box origin so that every particle lies inside jax-md's box [0, box_size).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np


class NeighborSearch(NamedTuple):
    """Neighbour search over a fixed box.

    allocate(position, extra_capacity=0) -> list (not jittable; sizes the buffers);
    update(position, nbrs) -> list (jittable; rebuilds only when a particle moved more than
    half the skin since the last build). ``cutoff`` [m] includes the skin.
    """

    allocate: Any
    update: Any
    cutoff: float
    origin: np.ndarray


def make_neighbor_search(
    box_lo, box_size, r_cutoff: float, skin: float, capacity_multiplier: float
) -> NeighborSearch:
    """Dense jax-md neighbour list for interactions within ``r_cutoff`` [m], skin ``skin`` [m]."""
    import jax.numpy as jnp
    from jax_md import partition, space

    displacement, _ = space.free()
    origin = np.asarray(box_lo, float)
    fns = partition.neighbor_list(
        displacement,
        jnp.asarray(box_size),
        r_cutoff=r_cutoff,
        dr_threshold=skin,
        capacity_multiplier=capacity_multiplier,
        format=partition.Dense,
    )

    def allocate(position, extra_capacity: int = 0):
        shifted = position - jnp.asarray(origin, position.dtype)
        return fns.allocate(shifted, extra_capacity=extra_capacity)

    def update(position, nbrs):
        return fns.update(position - jnp.asarray(origin, position.dtype), nbrs)

    return NeighborSearch(allocate, update, r_cutoff + skin, origin)


def did_overflow(nbrs) -> Any:
    """Whether the neighbour list (or its cell list) ran out of room (a device bool)."""
    return nbrs.did_buffer_overflow


def capacity(nbrs) -> int:
    """Neighbours stored per particle."""
    return int(nbrs.idx.shape[-1])
