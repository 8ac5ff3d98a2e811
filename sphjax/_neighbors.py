"""The one place sphjax talks to jax-md: cell-list neighbour lists (imported lazily).

jax-md takes seconds to import, so it is imported on first use only. Positions are shifted by
the box origin so that every particle lies inside jax-md's box [0, box_size).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

# The vmapped axis of sweeps and multi-member calibrations, over which neighbour rebuilds are
# decided jointly (``make_neighbor_search(..., batch_axis=MEMBER_AXIS)``).
MEMBER_AXIS = "member"


class NeighborSearch(NamedTuple):
    """Neighbour search over a fixed box.

    allocate(position, extra_capacity=0) -> list (not jittable; sizes the buffers);
    update(position, nbrs) -> list (jittable; rebuilds only when a particle moved more than
    half the skin since the last build); rebuild(position, nbrs) -> list rebuilt now, with the
    capacities and error flags of ``nbrs`` (jittable). ``cutoff`` [m] includes the skin.

    Under ``jax.vmap`` a per-member rebuild decision becomes a select that computes the rebuild
    for every member at every step; a search made with ``batch_axis`` (the vmap's
    ``axis_name``) decides once for the whole batch (rebuild all members when any one needs
    it), so the rebuild runs only at the rare steps that need it. Such a search can only be
    used inside ``jax.vmap(..., axis_name=batch_axis)``.
    """

    allocate: Any
    update: Any
    rebuild: Any
    cutoff: float
    origin: np.ndarray


def make_neighbor_search(
    box_lo,
    box_size,
    r_cutoff: float,
    skin: float,
    capacity_multiplier: float,
    batch_axis: str | None = None,
) -> NeighborSearch:
    """Dense jax-md neighbour list for interactions within ``r_cutoff`` [m], skin ``skin`` [m].

    batch_axis: name of the vmapped axis over which the rebuild is decided jointly (see
    :class:`NeighborSearch`); None for a single run.
    """
    import dataclasses

    import jax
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

    def rebuild(position, nbrs):
        # An infinitely distant reference position makes jax-md's own check rebuild the list.
        stale = dataclasses.replace(
            nbrs, reference_position=jnp.full_like(nbrs.reference_position, jnp.inf)
        )
        return fns.update(position - jnp.asarray(origin, position.dtype), stale)

    def update(position, nbrs):
        shifted = position - jnp.asarray(origin, position.dtype)
        if batch_axis is None:
            return fns.update(shifted, nbrs)
        # jax-md rebuilds when a particle moved more than half the skin (dr_threshold / 2).
        moved = jnp.sum((shifted - nbrs.reference_position) ** 2, axis=-1) > (0.5 * skin) ** 2
        any_member = jax.lax.psum(jnp.any(moved).astype(jnp.int32), batch_axis) > 0
        return jax.lax.cond(any_member, lambda nb: rebuild(position, nb), lambda nb: nb, nbrs)

    return NeighborSearch(allocate, update, rebuild, r_cutoff + skin, origin)


def did_overflow(nbrs) -> Any:
    """Whether the neighbour list (or its cell list) ran out of room (a device bool)."""
    return nbrs.did_buffer_overflow


def capacity(nbrs) -> int:
    """Neighbours stored per particle."""
    return int(nbrs.idx.shape[-1])
