"""SPH smoothing kernels in 2-D: one module per kernel family, each registering its kernels
in ``KERNELS`` on import (the names ``solver.kernel`` accepts).

A new kernel is a :class:`Kernel` passed to :func:`register_kernel`; see ``_base`` for what
its ``w`` and ``grad_factor`` must provide.
"""

from ._base import KERNELS, Kernel, get_kernel, register_kernel

# Import order is registration order, which is the order error messages list the names in:
# the default first, then the other compact kernels, the Gaussian last.
# isort: off
from .wendland import WENDLAND, WENDLAND_C4, wendland_1d
from .cubic import CUBIC
from .quadratic import QUADRATIC
from .gaussian import GAUSSIAN

# isort: on

__all__ = [
    "CUBIC",
    "GAUSSIAN",
    "KERNELS",
    "QUADRATIC",
    "WENDLAND",
    "WENDLAND_C4",
    "Kernel",
    "get_kernel",
    "register_kernel",
    "wendland_1d",
]
