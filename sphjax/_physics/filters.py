"""The Shepard density filter (as in SPHysics, every ~30 steps)."""

from __future__ import annotations

import jax.numpy as jnp

from .execution import Execution, default_execution
from .pairs import _blocked, _Pairs, _table


def shepard_filter(
    position, density, idx, active, mass, is_fluid, const, execution: Execution | None = None
):
    """Shepard-filtered density of fluid particles [kg/m^3] (SPHysics, every ~30 steps).

    rho_a = sum_b m_b W_ab / sum_b (m_b / rho_b) W_ab, self-contribution included.
    ``execution``: as for ``compute_rates``.
    """
    execution = default_execution() if execution is None else execution
    table, index = _table(position, active, is_fluid, mass, vol=mass / density)

    def block_sums(table, rows, idx_rows):
        pairs = _Pairs(table, index, rows, idx_rows, const.support)
        w = jnp.where(pairs.valid, const.kernel.w(pairs.r, const.h), 0.0)
        return jnp.sum(pairs.col("m") * w, axis=1), jnp.sum(pairs.col("vol") * w, axis=1)

    block = execution.block_for(idx.shape[1])
    num, den = _blocked(block_sums, table, idx, block, execution.row_devices)
    w0 = const.kernel.w(jnp.zeros((), position.dtype), const.h)
    filtered = (num + mass * w0) / (den + mass / density * w0)
    return jnp.where(jnp.asarray(is_fluid) & active, filtered, density)


__all__ = ["shepard_filter"]
