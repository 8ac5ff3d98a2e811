"""The one place sphjax talks to jax-md: cell-list neighbour lists (imported lazily).

jax-md is imported on first use only, and only the modules the neighbour list needs
(``jax_md.partition`` and what it imports: ``space``, ``util``, ``dataclasses``): the package's
``__init__`` imports every jax-md module, and its ``rigid_body`` compiles about 200 small
programs when imported, 8-13 s on this project's 2-core machine against well under 1 s for
the modules used here (see :func:`_jax_md_modules`). Positions are shifted by the box origin so
that every particle lies inside jax-md's box [0, box_size).
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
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


def _jax_md_modules():
    """``(jax_md.partition, jax_md.space)``, imported without running jax-md's ``__init__``.

    Where ``jax_md`` is already imported (by the user), its modules are used as they are.
    Otherwise a bare package module (its ``__path__`` only) stands in for ``jax_md`` while the
    two modules are imported, and is removed again: the submodules stay in ``sys.modules``, so
    a later ``import jax_md`` runs the package's ``__init__`` as usual and binds these same
    modules (``jax_md.partition is`` the one used here).
    """
    if "jax_md" not in sys.modules:
        spec = importlib.util.find_spec("jax_md")
        if spec is None or spec.submodule_search_locations is None:
            raise ImportError("jax-md is not installed: pip install jax-md (see pyproject.toml)")
        sys.modules["jax_md"] = importlib.util.module_from_spec(spec)
        try:
            partition = importlib.import_module("jax_md.partition")
            space = importlib.import_module("jax_md.space")
        finally:
            del sys.modules["jax_md"]
        return partition, space
    from jax_md import partition, space

    return partition, space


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

    partition, space = _jax_md_modules()
    displacement, _ = space.free()
    origin = np.asarray(box_lo, float)
    box = jnp.asarray(box_size)
    fns = partition.neighbor_list(
        displacement,
        box,
        r_cutoff=r_cutoff,
        dr_threshold=skin,
        capacity_multiplier=capacity_multiplier,
        format=partition.Dense,
    )

    cutoff = r_cutoff + skin
    # jax-md's condition for using a cell list (in float32, as jax-md holds the box), in NumPy:
    # as JAX operations outside jit each would be compiled for the flume's box.
    if np.all(np.float32(cutoff) < np.asarray(box_size, np.float32) / np.float32(3.0)):
        cells = _CellListAllocation(partition, fns, box, cutoff, capacity_multiplier)
    else:
        cells = None

    def allocate(position, extra_capacity: int = 0):
        shifted = position - jnp.asarray(origin, position.dtype)
        if cells is None:
            return fns.allocate(shifted, extra_capacity=extra_capacity)
        return cells.allocate(shifted, extra_capacity)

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

    return NeighborSearch(allocate, update, rebuild, cutoff, origin)


class _CellListAllocation:
    """jax-md's ``allocate`` of a dense cell-list neighbour list, in two jitted programs.

    jax-md allocates eagerly: it runs some forty JAX operations one by one, each compiled for
    the flume's particle count, 3.0-3.4 s for the 229-particle tiny flume on the 2-core machine
    (compiling the whole time step takes about as long). The sizes it picks depend on the
    data, so ``allocate`` itself cannot be jitted; the same steps are done here instead, in
    1.2 s: (1) the fullest cell, jitted, gives the cell capacity (jax-md's
    ``_estimate_cell_capacity``: int(max filling * capacity_multiplier) + extra_capacity);
    (2) the list built by jax-md's own jitted ``update`` with room for every candidate gives
    the largest neighbour count; (3) that list cut to jax-md's capacity int(count *
    capacity_multiplier + extra_capacity), clipped as jax-md clips it, and flagged as
    overflowing where the cut drops neighbours. The result equals ``fns.allocate``'s
    (indices, capacities, error flags: ``tests/test_neighbors.py``), and its cell-list
    functions are the same object from one allocation to the next.
    """

    def __init__(self, partition, fns, box, cutoff: float, capacity_multiplier: float):
        import jax
        import jax.numpy as jnp

        self._partition, self._fns = partition, fns
        self.cutoff, self.multiplier = cutoff, capacity_multiplier
        self.cell_fns = partition.cell_list(box, cutoff, capacity_multiplier)
        # As jax-md's cell_list holds the box, and the cell size it derives from it.
        box_cells = np.reshape(np.array(box), (1, -1))
        _, cell_size, _, _ = partition._cell_dimensions(box_cells.size, box_cells, cutoff)
        self._fullest_cell = jax.jit(
            lambda p: jnp.max(partition.count_cell_filling(p, box_cells, cell_size))
        )
        self._build = jax.jit(fns.update)
        self._count = jax.jit(lambda idx: jnp.max(jnp.sum(idx < idx.shape[0], axis=1)))

    def _template(self, position, cell_capacity: int, max_occupancy: int):
        import jax.numpy as jnp

        p = self._partition
        return p.NeighborList(
            idx=jnp.zeros((position.shape[0], max_occupancy), jnp.int32),
            reference_position=jnp.full_like(position, jnp.inf),  # rebuilt at once
            error=p.PartitionError(jnp.zeros((), jnp.uint8)),
            cell_list_capacity=cell_capacity,
            max_occupancy=max_occupancy,
            format=p.Dense,
            cell_size=self.cutoff,
            cell_list_fn=self.cell_fns,
            update_fn=self._fns.update,
        )

    def allocate(self, position, extra_capacity: int = 0):
        import dataclasses

        import jax.numpy as jnp

        n, dim = position.shape
        fullest = int(self._fullest_cell(position))
        cell_capacity = int(fullest * self.multiplier) + extra_capacity
        # Candidates: every particle slot of the 3^dim cells around a particle's own.
        width = min(3**dim * cell_capacity, n - 1)
        wide = self._build(position, self._template(position, cell_capacity, width))
        occupancy = int(self._count(wide.idx))
        max_occupancy = min(int(occupancy * self.multiplier + extra_capacity), width)
        # jax-md packs each row's neighbours first: the list at the chosen capacity is the
        # wide one cut to it, flagged as overflowing where the cut drops neighbours.
        idx = np.asarray(wide.idx)[:, :max_occupancy]
        error = wide.error.update(
            self._partition.PartitionErrorCode.NEIGHBOR_LIST_OVERFLOW, occupancy > max_occupancy
        )
        return dataclasses.replace(
            wide, idx=jnp.asarray(idx), error=error, max_occupancy=max_occupancy
        )


def did_overflow(nbrs) -> Any:
    """Whether the neighbour list (or its cell list) ran out of room (a device bool)."""
    return nbrs.did_buffer_overflow


def capacity(nbrs) -> int:
    """Neighbours stored per particle."""
    return int(nbrs.idx.shape[-1])
