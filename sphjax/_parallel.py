"""Splitting the pair sums of one run over several local devices, by particle rows.

On a CPU, XLA runs the loop over blocks of the pair sums (``sphjax._physics._blocked``) on
one core: a second core added nothing measurable at 21k particles on this project's 2-core
machine (one SPH rate evaluation 19.7 ms with both cores, 15.0 ms pinned to one). Declaring
one JAX CPU device per core and splitting the rows of the pair sums over them (``shard_map``:
each device evaluates the rates of its own particles, reading every particle's columns)
puts every core to work: 9.4-10.2 ms against 19.7-20.3 ms for the same evaluation on one
device, in the same run. The rest of a step (integration, boundary motion, neighbour
search) is cheap elementwise work and runs on every device alike.

``configure_cpu_devices`` asks JAX for one CPU device per core available to this process
(``os.sched_getaffinity``) when sphjax is imported, unless JAX's backends already exist, the
user chose a CPU device count (``jax_num_cpu_devices``, or ``XLA_FLAGS`` with
``--xla_force_host_platform_device_count``), or the environment variable
``SPHJAX_CPU_DEVICES`` says otherwise (``SPHJAX_CPU_DEVICES=1`` keeps JAX's single CPU
device). ``solver.row_devices`` ("auto": every local device when the default backend is the
CPU and the run has at least ``SPLIT_MIN_PARTICLES`` particles, else 1) sets how many of them
one run uses; ``resolve_row_devices`` checks it. Eager calls of the rates (outside ``jit``)
are not split.
"""

from __future__ import annotations

import os

import jax
import jax.numpy as jnp
import numpy as np

ROWS_AXIS = "rows"
ENV_CPU_DEVICES = "SPHJAX_CPU_DEVICES"


def _available_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def configure_cpu_devices() -> int | None:
    """Ask JAX for one CPU device per available core, where nothing says otherwise.

    Returns the device count set, or None where it left JAX's choice alone. A bad
    ``SPHJAX_CPU_DEVICES`` is an error naming the variable and its value.
    """
    value = os.environ.get(ENV_CPU_DEVICES)
    if value is not None:
        try:
            n = int(value)
        except ValueError:
            n = 0
        if n < 1:
            raise ValueError(
                f"{ENV_CPU_DEVICES} = {value!r}: must be a whole number of CPU devices >= 1"
            )
    else:
        n = _available_cores()
    if "xla_force_host_platform_device_count" in os.environ.get("XLA_FLAGS", ""):
        return None
    if jax.config.jax_num_cpu_devices != -1:
        return None
    try:
        from jax._src.xla_bridge import backends_are_initialized
    except ImportError:  # a JAX without it: leave the device count alone
        return None
    if backends_are_initialized() or n <= 1:
        return None
    jax.config.update("jax_num_cpu_devices", n)
    return n


# "auto" splits the pair sums of runs with at least this many particles: from about two
# thousand particles a split step is faster (benchmarks/results/*row_split*), while flumes of
# a few hundred particles gain nothing and pay the devices' synchronisation and a longer
# compile.
SPLIT_MIN_PARTICLES = 2000


def resolve_row_devices(row_devices, n_particles: int) -> int:
    """Devices the pair sums of a run of ``n_particles`` are split over, from
    ``solver.row_devices``.

    "auto": every local device when the default backend is the CPU (one per core, see
    ``configure_cpu_devices``) and the run has at least ``SPLIT_MIN_PARTICLES`` particles;
    else 1 (a single GPU runs the pair sums in one pass; sweeps shard their members over
    several devices instead). An int must not exceed the local device count.
    """
    n_local = len(jax.local_devices())
    if row_devices == "auto":
        on_cpu = jax.default_backend() == "cpu"
        return n_local if on_cpu and n_particles >= SPLIT_MIN_PARTICLES else 1
    n = int(row_devices)
    if not 1 <= n <= n_local:
        from ._config import CaseError  # the case asks for more devices than this machine has

        raise CaseError(
            f"solver.row_devices = {row_devices!r}: must be 'auto' or a whole number from 1 "
            f"to the {n_local} local device(s) ({jax.default_backend()})"
        )
    return n


def row_sharded(fn, devices: int):
    """``fn(table, rows, idx_rows)`` with the leading (row) axis of ``rows`` and ``idx_rows``
    split over ``devices`` local devices (``shard_map``); every device reads the whole
    ``table``. The row count must be a multiple of ``devices``; ``fn`` must not close over
    traced arrays (pass them in ``table``)."""
    mesh = jax.sharding.Mesh(np.asarray(jax.local_devices()[:devices]), (ROWS_AXIS,))
    rows = jax.sharding.PartitionSpec(ROWS_AXIS)
    whole = jax.sharding.PartitionSpec()

    def gathered(table, rows, idx_rows):
        # Every device gets every row's result back, so the rest of the step sees whole
        # arrays, as without the split: a step's outputs keep its inputs' shardings and a
        # compiled step never sees new ones. Each device writes its rows into zeros and the
        # devices sum (exact: x + 0 = x); a psum is replicated by type, so reverse mode
        # transposes it correctly, where all_gather's result would count as device-varying.
        out = fn(table, rows, idx_rows)
        offset = jax.lax.axis_index(ROWS_AXIS) * rows.shape[0]

        def whole(a):
            full = jnp.zeros((devices * a.shape[0],) + a.shape[1:], a.dtype)
            full = jax.lax.dynamic_update_slice_in_dim(full, a, offset, axis=0)
            return jax.lax.psum(full, ROWS_AXIS)

        return jax.tree.map(whole, out)

    return jax.shard_map(gathered, mesh=mesh, in_specs=(whole, rows, rows), out_specs=whole)


__all__ = [
    "SPLIT_MIN_PARTICLES",
    "configure_cpu_devices",
    "resolve_row_devices",
    "row_sharded",
]
