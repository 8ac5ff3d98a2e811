"""The paddle's rigid-body motion as the flume model reads it: ``motion(params, t)``.

The model asks one object for the paddle's horizontal motion, so that any motion law (a
piston law of ``sphjax._wavemaker``, a measured signal) plugs in without touching the
model. ``RigidPiston`` adapts today's ``PaddleLaw``.
"""

from __future__ import annotations

import dataclasses

from ._wavemaker import FIRST_ORDER, PaddleLaw, WavemakerParams, _kinematics


@dataclasses.dataclass(frozen=True)
class RigidPiston:
    """A rigid piston paddle moving horizontally by ``law`` (hashable).

    ``motion(params, t) -> (dx, vx, ax)``: horizontal displacement from rest [m], velocity
    [m/s] and acceleration [m/s^2] at time t [s], the same values as
    ``paddle_motion``/``paddle_acceleration`` with ``law``.
    """

    law: PaddleLaw = FIRST_ORDER

    def motion(self, params: WavemakerParams, t):
        return _kinematics(params, t, self.law)


__all__ = ["RigidPiston"]
