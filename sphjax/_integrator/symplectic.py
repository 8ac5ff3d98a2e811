"""The symplectic (position-Verlet predictor-corrector) step of SPHysics / DualSPHysics.

The state caches the rates at its own time level, so each step evaluates the rates once at
the half step and once at the new time level (the latter is the next step's predictor
input). Second order.
"""

from __future__ import annotations

import dataclasses

from ._base import Integrator, model_dt, register


@register
@dataclasses.dataclass(frozen=True)
class Symplectic(Integrator):
    """Two rate evaluations per step (at n + 1/2 and at n + 1)::

    predictor:  r' = r + dt/2 (v + drift),  v' = v + dt/2 F,  rho' = rho + dt/2 D
    corrector:  v(n+1) = v + dt F',  r(n+1) = r + dt ((v(n+1) + v) / 2 + drift')
                rho(n+1) = rho (2 - e) / (2 + e),  e = -(D' / rho') dt
    """

    name = "symplectic"

    def build(self, model, dt: float):
        dt = model_dt(model, dt)

        def step_fn(state, nbrs, params, **kwargs):
            # jax-md style: a variable-step run passes this step's dt [s] and its start time
            # t [s] (``sphjax._timestep``); by default dt is the fixed one, t = step * dt.
            t = kwargs.pop("t", None)
            t = self.time(state, dt) if t is None else t
            dt_step = kwargs.pop("dt", dt)
            half = 0.5 * dt_step
            # Predictor to n + 1/2.
            pos_half = state.position + half * (state.velocity + state.drift)
            vel_half = state.velocity + half * state.acceleration
            rho_half = state.density + half * state.density_rate
            pos_half, vel_half, rho_half = model.impose(
                pos_half, vel_half, rho_half, params, t + half
            )
            nbrs = model.update_neighbors(pos_half, nbrs)
            acc_half, drho_half, drift_half, _ = model.rates(
                pos_half, vel_half, rho_half, nbrs, state.active, params, t + half
            )
            # Corrector to n + 1.
            vel = state.velocity + dt_step * acc_half
            pos = state.position + dt_step * (0.5 * (vel + state.velocity) + drift_half)
            eps = -(drho_half / rho_half) * dt_step
            rho = state.density * (2.0 - eps) / (2.0 + eps)
            return model.finish(state, pos, vel, rho, nbrs, params, t + dt_step)

        return model.init, step_fn, self.refresh(model, dt)


__all__ = ["Symplectic"]
