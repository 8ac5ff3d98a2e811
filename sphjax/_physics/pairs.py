"""Pair machinery of the rates: the column table, one block's gathered neighbour data, and
the pair sums over blocks of particles (and over devices).

Pair sums use a dense neighbour list ``idx`` (N, K) whose padding entries equal N.
"""

from __future__ import annotations

from functools import partial

import jax
import jax.numpy as jnp

from .._parallel import row_sharded


class _Pairs:
    """Neighbour quantities of a dense list for one block of particles, gathered in one pass.

    ``table`` (N, F) holds every particle's columns (named by ``index``, see ``_table``);
    ``rows`` (B, F) are the rows of the block's own particles and ``idx`` (B, K) their
    neighbour indices (padding entries equal N). The neighbours' columns are gathered once as
    (B, K, F): one row gather instead of one per field. ``col(name)`` gives the neighbours'
    column (B, K), ``own(name)`` the particles' own (B, 1); "m" is the mass [kg/m].
    """

    def __init__(self, table, index, rows, idx, support):
        n = table.shape[0]
        self._index, self._rows = index, rows
        valid = idx < n
        self._nb = table[jnp.where(valid, idx, 0)]  # (B, K, F)
        r_ab = jnp.stack([self.own("x") - self.col("x"), self.own("z") - self.col("z")], -1)
        r2 = jnp.sum(r_ab * r_ab, axis=-1)
        # The mass column carries the flags in its sign (see ``_table``).
        own_code, nb_code = self._own("m"), self._col("m")
        self.own_fluid, self.nb_fluid = own_code > 0.0, nb_code > 0.0
        self.own_active = own_code != 0.0
        valid = valid & self.own_active & (nb_code != 0.0) & (r2 < support**2)
        # Boundary particles interact with fluid only (dynamic boundary condition).
        valid = valid & (self.own_fluid | self.nb_fluid)
        self.valid, self.r_ab = valid, r_ab
        self.r2 = jnp.where(valid, r2, support**2)
        self.r = jnp.sqrt(self.r2)

    def has(self, name) -> bool:
        """Whether the table has the column ``name``."""
        return name in self._index

    def _col(self, name):
        return self._nb[..., self._index[name]]

    def _own(self, name):
        return self._rows[:, self._index[name]][:, None]

    def col(self, name):
        value = self._col(name)
        return jnp.abs(value) if name == "m" else value

    def own(self, name):
        value = self._own(name)
        return jnp.abs(value) if name == "m" else value


def _table(position, active, is_fluid, mass, **fields):
    """The (N, F) column table of every particle and its column index.

    Columns x, z [m], m and ``fields``. The flags ride in the mass column, which saves a
    gathered column per pair: m for an active fluid particle, -m for an active boundary
    particle, 0 for an inactive one (masses are positive; an inactive particle's pairs are
    all invalid, so its mass is never read). ``_Pairs.col("m")`` gives the mass back.
    """
    fluid = jnp.asarray(is_fluid)
    code = jnp.where(active, jnp.where(fluid, mass, -mass), 0.0).astype(position.dtype)
    cols = {"x": position[:, 0], "z": position[:, 1], "m": code, **fields}
    return jnp.stack(list(cols.values()), axis=1), {name: i for i, name in enumerate(cols)}


def _blocked(body, table, idx, block: int, devices: int = 1):
    """``body(table, rows, idx_rows)`` over blocks of ``block`` particles (``lax.map``; 0: one
    block), with the rows split over ``devices`` local devices (``sphjax._parallel``; 1: no
    split). ``body`` reads every particle's columns from its ``table`` argument.

    On a CPU a block's gathered neighbour data, (block, K, F), stays in cache, where the whole
    (N, K, F) array would not (benchmarks/results/profile_step_*). The rows are padded to
    whole blocks (and devices) with copies of particle 0 that have no neighbours; their
    results are dropped.
    """
    n = table.shape[0]
    if not isinstance(table, jax.core.Tracer):
        devices = 1  # an eager call (outside jit) would compile a new split program each time
    per_device = -(-n // devices)
    if 0 < block < per_device:
        per_device = -(-per_device // block) * block
    else:
        block = 0
    if devices <= 1 and block == 0:
        return body(table, table, idx)
    if devices > 1 and per_device * devices == n:
        # Split rows that are the table itself would let the compiler give the table, and
        # through it the step's state, the rows' sharding: keep at least one padding row.
        per_device += block or 1
    total = per_device * devices
    rows = jnp.concatenate([table, jnp.broadcast_to(table[:1], (total - n, table.shape[1]))])
    idx = jnp.concatenate([idx, jnp.full((total - n, idx.shape[1]), n, idx.dtype)])
    local = partial(_map_blocks, body, block=block) if block else body
    if devices > 1:
        local = row_sharded(local, devices)
    out = local(table, rows, idx)
    return jax.tree.map(lambda a: a[:n], out)


def _map_blocks(body, table, rows, idx, block: int):
    """``body(table, rows, idx)`` over consecutive blocks of ``block`` rows (the row count is
    a multiple of ``block``)."""
    # Under reverse mode, each block's pair terms are recomputed in the backward pass rather
    # than stored for all blocks: the recomputation stays in cache, where the stored (N, K)
    # residuals of every pair term would stream through memory (values are unchanged; the
    # cost is in benchmarks/results/gradient_cost_*).
    n_blocks = rows.shape[0] // block
    out = jax.lax.map(
        lambda blk: jax.checkpoint(body)(table, *blk),
        (rows.reshape(n_blocks, block, -1), idx.reshape(n_blocks, block, -1)),
    )
    return jax.tree.map(lambda a: a.reshape((n_blocks * block,) + a.shape[2:]), out)


__all__: list[str] = []
