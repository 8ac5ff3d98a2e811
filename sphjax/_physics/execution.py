"""How the pair sums run on a platform: blocks of particles, and the devices the rows are split
over. Execution strategy only: results do not depend on it beyond round-off, so it is kept
apart from the physics in ``SPHConstants``.

On a CPU the pair sums run in blocks sized for the cache (a block's gathered neighbour data,
(block, K, F), stays in cache where the whole (N, K, F) array would not), with the rows split
over one JAX CPU device per core for runs large enough (``sphjax._parallel``). On a GPU they
run in one pass on one device: its memory holds the whole gathered array, and a loop over
blocks would serialise work the device runs in parallel.
"""

from __future__ import annotations

import dataclasses
import math

import jax

from .._parallel import resolve_row_devices

AUTO_BLOCK = -1  # Execution.pair_block: sized for a CPU's cache from the list capacity
_BLOCK_PAIRS = 16384  # pair slots per block on a CPU: ~16k keeps a block's data in cache
PLATFORMS = ("cpu", "gpu", "tpu")


@dataclasses.dataclass(frozen=True)
class Execution:
    """How the pair sums run (hashable: safe as a static jit argument).

    pair_block: particles per block of the pair sums (0 = all at once; ``AUTO_BLOCK`` = the
    CPU rule of ``cpu_block``, applied to the neighbour-list capacity when the sums are
    traced); row_devices: local devices the rows of the pair sums are split over (1 = no
    split, ``sphjax._parallel``).
    """

    pair_block: int = 0
    row_devices: int = 1

    def block_for(self, capacity: int) -> int:
        """Particles per block for a list of ``capacity`` neighbours per particle."""
        return cpu_block(capacity) if self.pair_block == AUTO_BLOCK else int(self.pair_block)

    @classmethod
    def for_platform(
        cls, platform: str, pair_block="auto", row_devices="auto", n_particles: int = 0
    ) -> Execution:
        """The strategy for ``platform`` ("cpu"; "gpu" or "tpu": an accelerator), with the
        ``solver.pair_block`` and ``solver.row_devices`` values ("auto": the platform's
        choice; else they override it) of a run of ``n_particles`` particles.

        CPU: blocks from the list capacity (``cpu_block``), rows split over every local
        device from ``SPLIT_MIN_PARTICLES`` particles on (``sphjax._parallel``). Accelerator:
        one pass, no split.
        """
        if platform not in PLATFORMS:
            raise ValueError(f"platform = {platform!r}: must be one of {', '.join(PLATFORMS)}")
        on_cpu = platform == "cpu"
        if pair_block in ("auto", AUTO_BLOCK):
            block = AUTO_BLOCK if on_cpu else 0
        else:
            block = int(pair_block)
        if row_devices == "auto" and not on_cpu:
            devices = 1
        else:
            devices = resolve_row_devices(row_devices, n_particles)
        return cls(pair_block=block, row_devices=devices)


def default_execution() -> Execution:
    """The strategy of JAX's default backend for a call that names none (no row split)."""
    return Execution.for_platform(_platform(jax.default_backend()), row_devices=1)


def _platform(backend: str) -> str:
    return backend if backend in PLATFORMS else "gpu"


def platform_execution(pair_block="auto", row_devices="auto", n_particles: int = 0):
    """``Execution.for_platform`` for JAX's default backend."""
    return Execution.for_platform(
        _platform(jax.default_backend()), pair_block, row_devices, n_particles
    )


def cpu_block(capacity: int) -> int:
    """Particles per block on a CPU for a list of ``capacity`` neighbours per particle: the
    power of two nearest 16384 / capacity (256 at the default h = 1.6 dp, 512 at 1.3 dp),
    clamped to [64, 4096]."""
    block = 2 ** round(math.log2(_BLOCK_PAIRS / max(1, capacity)))
    return int(min(4096, max(64, block)))


def resolve_pair_block(pair_block, capacity: int) -> int:
    """Particles per block on JAX's default backend for ``solver.pair_block`` ("auto" or
    ``AUTO_BLOCK``, 0, or a size) and a list of ``capacity`` neighbours per particle: "auto"
    is ``cpu_block`` on a CPU, 0 (one pass) off it."""
    return platform_execution(pair_block, row_devices=1).block_for(capacity)


__all__ = [
    "AUTO_BLOCK",
    "Execution",
    "cpu_block",
    "default_execution",
    "platform_execution",
    "resolve_pair_block",
]
