"""The kernel type and the registry of kernels by name.

A kernel gives ``w(r, h)`` [1/m^2] and ``grad_factor(r, h)`` = (dW/dr) / r [1/m^4], so that
grad_a W_ab = r_ab * grad_factor(|r_ab|, h). Writing the gradient this way avoids the 0/0 at
r = 0 and keeps pair terms smooth (and differentiable) where W and dW/dr vanish at the support.
Both take r [m] >= 0 and h [m] > 0, broadcast like NumPy, and must return finite values (and
finite derivatives under JAX) for every r >= 0, including r = 0 and r beyond the support.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable


@dataclasses.dataclass(frozen=True)
class Kernel:
    """A 2-D smoothing kernel (hashable: part of the static SPH constants).

    name: the name ``solver.kernel`` selects it by; w: (r [m], h [m]) -> W [1/m^2];
    grad_factor: (r [m], h [m]) -> (dW/dr) / r [1/m^4]; support: radius beyond which W = 0,
    in units of h [-] (the neighbour cutoff is ``support * h``).
    """

    name: str
    w: Callable
    grad_factor: Callable
    support: float = 2.0


KERNELS: dict[str, Kernel] = {}


def register_kernel(kernel: Kernel) -> Kernel:
    """Add ``kernel`` to ``KERNELS`` under its name (which must be new) and return it."""
    if not isinstance(kernel, Kernel):
        raise TypeError(f"register_kernel expects a Kernel, got {type(kernel).__name__}")
    if kernel.name in KERNELS:
        raise ValueError(f"a kernel named {kernel.name!r} is already registered")
    if not kernel.support > 0.0:
        raise ValueError(f"kernel {kernel.name!r}: support must be > 0, got {kernel.support!r}")
    KERNELS[kernel.name] = kernel
    return kernel


def get_kernel(name: str) -> Kernel:
    """The registered kernel called ``name`` (one of ``KERNELS``)."""
    try:
        return KERNELS[name]
    except KeyError:
        raise ValueError(
            f"kernel = {name!r}: must be one of {', '.join(map(repr, KERNELS))}"
        ) from None
