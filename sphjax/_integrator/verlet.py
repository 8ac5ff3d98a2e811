"""The Verlet scheme of DualSPHysics: one rate evaluation per step."""

from __future__ import annotations

import dataclasses

import jax.numpy as jnp

from ._base import Integrator, model_dt, register


@register
@dataclasses.dataclass(frozen=True)
class Verlet(Integrator):
    """One rate evaluation per step (half the work of ``Symplectic``)::

        v(n+1) = v(n-1) + 2 dt F(n);  rho(n+1) = rho(n-1) + 2 dt D(n)
        r(n+1) = r(n) + dt (v(n) + drift(n)) + dt^2 / 2 F(n)

    with the rates F, D, drift at level n, and every ``euler_every`` steps (and the first) an
    Euler step v(n+1) = v(n) + dt F(n), rho(n+1) = rho(n) + dt D(n) that keeps the even and
    odd steps from drifting apart (Monaghan 1994; DualSPHysics' ``VerletSteps`` = 40).

    euler_every: steps between Euler steps [-], >= 1 (``solver.verlet_euler_every``).
    """

    name = "verlet"
    euler_every: int = 40

    def __post_init__(self):
        if isinstance(self.euler_every, bool) or not isinstance(self.euler_every, int):
            raise TypeError(f"Verlet.euler_every = {self.euler_every!r}: expected an int")
        if self.euler_every < 1:
            raise ValueError(f"Verlet.euler_every = {self.euler_every}: must be >= 1")

    @classmethod
    def from_case(cls, solver) -> Verlet:
        return cls(euler_every=solver.verlet_euler_every)

    def build(self, model, dt: float):
        dt = model_dt(model, dt)
        euler_every = self.euler_every

        def init_fn(nbrs, params):
            state = model.init(nbrs, params)
            return state.replace(previous=(state.velocity, state.density))

        def step_fn(state, nbrs, params):
            t = self.time(state, dt)
            vel_prev, rho_prev = state.previous
            euler = state.step % euler_every == 0
            vel_base = jnp.where(euler, state.velocity, vel_prev)
            rho_base = jnp.where(euler, state.density, rho_prev)
            span = jnp.where(euler, dt, 2.0 * dt)
            vel = vel_base + span * state.acceleration
            rho = rho_base + span * state.density_rate
            pos = (
                state.position
                + dt * (state.velocity + state.drift)
                + (0.5 * dt * dt) * state.acceleration
            )
            previous = (state.velocity, state.density)
            return model.finish(state, pos, vel, rho, nbrs, params, t + dt, previous)

        return init_fn, step_fn, self.refresh(model, dt)


__all__ = ["Verlet"]
