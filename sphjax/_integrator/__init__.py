"""Time integrators, one module per option, registered in ``INTEGRATORS``.

``solver.integrator`` names one: "symplectic" (``symplectic.Symplectic``), "verlet"
(``verlet.Verlet``). ``Integrator.build(model, dt)`` gives ``(init_fn, step_fn, refresh_fn)``.
"""

from .._state import DENSITY, ESCAPED, NAN, OK, STATUS_MESSAGES, SPHState
from ._base import INTEGRATORS, Integrator, register
from .symplectic import Symplectic
from .verlet import Verlet

__all__ = [
    "DENSITY",
    "ESCAPED",
    "INTEGRATORS",
    "NAN",
    "OK",
    "STATUS_MESSAGES",
    "SPHState",
    "Integrator",
    "Symplectic",
    "Verlet",
    "register",
]
