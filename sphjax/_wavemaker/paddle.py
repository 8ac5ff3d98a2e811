"""Paddles: how a scalar paddle signal moves the paddle's particles.

A paddle has ``motion(params, t) -> (dx, vx, ax)``: the signal's displacement [m], velocity
[m/s] and acceleration [m/s^2] at time t [s] (``params``: a ``WavemakerParams``, mapped
through the paddle's ``PaddleLaw``, or a general signal), and ``displace(rest_positions, dx)``
/ ``velocity(rest_positions, dx, vx)`` / ``acceleration(rest_positions, dx, vx, ax)``, which
map that scalar motion onto the positions [m], velocities [m/s] and accelerations [m/s^2] of
particles at rest positions (P, 2) [m]. ``Piston`` translates rigidly; ``Flap`` rotates
about a hinge, one more class on the same interface. The flume model
(``sphjax._model.FlumeModel``) moves the paddle's particles through these three maps only.
"""

from __future__ import annotations

import dataclasses

import jax.numpy as jnp

from .envelope import Envelope
from .regular import FIRST_ORDER, PaddleLaw, as_signal


@dataclasses.dataclass(frozen=True)
class Piston:
    """A rigid piston: every paddle particle moves by (dx, 0).

    law: the static motion law a ``WavemakerParams`` is mapped through (``PaddleLaw``).
    """

    law: PaddleLaw = FIRST_ORDER

    def signal(self, params):
        """The general signal of ``params`` (``as_signal``)."""
        return as_signal(params, self.law)

    def motion(self, params, t):
        """(dx [m], vx [m/s], ax [m/s^2]) of the paddle at time t [s]."""
        return self.signal(params).kinematics(t)

    def displace(self, rest_positions, dx):
        """Positions (P, 2) [m] of particles at ``rest_positions`` (P, 2) [m] moved by dx [m]."""
        rest_positions = jnp.asarray(rest_positions)
        dx = jnp.asarray(dx, rest_positions.dtype)
        return rest_positions + jnp.stack([dx, jnp.zeros_like(dx)])

    def velocity(self, rest_positions, dx, vx):
        """Velocities (P, 2) [m/s] of the particles: (vx, 0) for all."""
        rest_positions = jnp.asarray(rest_positions)
        vx = jnp.asarray(vx, rest_positions.dtype)
        return jnp.broadcast_to(jnp.stack([vx, jnp.zeros_like(vx)]), rest_positions.shape)

    def acceleration(self, rest_positions, dx, vx, ax):
        """Accelerations (P, 2) [m/s^2] of the particles: (ax, 0) for all."""
        rest_positions = jnp.asarray(rest_positions)
        ax = jnp.asarray(ax, rest_positions.dtype)
        return jnp.broadcast_to(jnp.stack([ax, jnp.zeros_like(ax)]), rest_positions.shape)

    def envelope(self, params) -> Envelope:
        """The envelope of the motion of concrete ``params`` (``Envelope.of``)."""
        return Envelope.of(self.signal(params))


@dataclasses.dataclass(frozen=True)
class Flap:
    """A flap: a rigid plate rotating about a hinge at (hinge_x, hinge_z) [m].

    The signal's displacement dx [m] is the horizontal displacement of the plate's point at
    ``reference_z`` [m] (default the still-water level, z = 0), a lever arm
    L = reference_z - hinge_z > 0 above the hinge: the plate turns by theta = asin(dx / L),
    so to first order each particle moves by dx (z - hinge_z) / L, in proportion to its height
    above the hinge. hinge_z = -depth is a bed-hinged flap. law: as ``Piston``'s.
    """

    hinge_z: float
    reference_z: float = 0.0
    hinge_x: float = 0.0
    law: PaddleLaw = FIRST_ORDER

    def __post_init__(self):
        if not self.reference_z > self.hinge_z:
            raise ValueError(
                f"Flap.reference_z = {self.reference_z!r}: must be above hinge_z = "
                f"{self.hinge_z!r} [m]"
            )

    @property
    def lever(self) -> float:
        """Lever arm L = reference_z - hinge_z [m]."""
        return self.reference_z - self.hinge_z

    def signal(self, params):
        return as_signal(params, self.law)

    def motion(self, params, t):
        """(dx [m], vx [m/s], ax [m/s^2]) of the reference point at time t [s]."""
        return self.signal(params).kinematics(t)

    def angle(self, dx):
        """Rotation theta [rad] (positive: the top towards +x) for the displacement dx [m]."""
        return jnp.arcsin(dx / self.lever)

    def displace(self, rest_positions, dx):
        """Positions (P, 2) [m] of the plate's particles at ``rest_positions`` turned by
        ``angle(dx)`` about the hinge."""
        rest_positions = jnp.asarray(rest_positions)
        theta = self.angle(jnp.asarray(dx, rest_positions.dtype))
        c, s = jnp.cos(theta), jnp.sin(theta)
        rx = rest_positions[:, 0] - self.hinge_x
        rz = rest_positions[:, 1] - self.hinge_z
        # Clockwise in the x-z plane: a point above the hinge moves towards +x.
        x = self.hinge_x + c * rx + s * rz
        z = self.hinge_z - s * rx + c * rz
        return jnp.stack([x, z], axis=1)

    def velocity(self, rest_positions, dx, vx):
        """Velocities (P, 2) [m/s]: omega x r, omega = d theta / dt = vx / (L cos theta)."""
        moved = self.displace(rest_positions, dx)
        theta = self.angle(jnp.asarray(dx, moved.dtype))
        omega = vx / (self.lever * jnp.cos(theta))
        return jnp.stack(
            [omega * (moved[:, 1] - self.hinge_z), -omega * (moved[:, 0] - self.hinge_x)], axis=1
        )

    def acceleration(self, rest_positions, dx, vx, ax):
        """Accelerations (P, 2) [m/s^2] of rigid rotation: alpha x r - omega^2 r, with
        omega = vx / (L cos theta) and alpha = d omega / dt
        = ax / (L cos theta) + omega vx sin theta / (L cos^2 theta)."""
        moved = self.displace(rest_positions, dx)
        theta = self.angle(jnp.asarray(dx, moved.dtype))
        c = self.lever * jnp.cos(theta)
        omega = vx / c
        alpha = ax / c + omega * vx * jnp.sin(theta) / (c * jnp.cos(theta))
        rx, rz = moved[:, 0] - self.hinge_x, moved[:, 1] - self.hinge_z
        return jnp.stack([alpha * rz - omega**2 * rx, -alpha * rx - omega**2 * rz], axis=1)
