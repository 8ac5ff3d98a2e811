"""Zones: regions of the tank in which an after-step treatment acts on the fluid.

A zone is an after-step treatment (``sphjax._treatments``: ``needs_neighbors`` and
``apply(step, pos, vel, rho, active, nbrs) -> (pos, vel, rho, active)``) that a case section
switches on. ``ZONES`` maps the section's name to the zone's class, whose
``from_case(case, layout, dt, dtype)`` builds it for a run of fixed step ``dt`` [s];
``zones_of`` builds those of the sections a case gives. The flume model runs them after its
own treatments (``default_treatments``). A zone's bounds are static (set-up time); it must be
a smooth function of the state, so that runs through it stay differentiable and vmappable.

- ``damping``: ``DampingZone``, the passive absorption zone of ``[damping]``.
"""

from __future__ import annotations

from .damping import DampingZone

ZONES: dict[str, type] = {"damping": DampingZone}


def zones_of(case, layout, dt: float, dtype) -> tuple:
    """The zones of ``case``'s sections (those it gives), for steps of ``dt`` [s]."""
    return tuple(
        cls.from_case(case, layout, dt, dtype)
        for section, cls in ZONES.items()
        if getattr(case, section, None) is not None
    )


__all__ = ["ZONES", "DampingZone", "zones_of"]
