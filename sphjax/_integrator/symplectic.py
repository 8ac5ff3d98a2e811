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

        def step_fn(state, nbrs, params):
            t = self.time(state, dt)
            half = 0.5 * dt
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
            vel = state.velocity + dt * acc_half
            pos = state.position + dt * (0.5 * (vel + state.velocity) + drift_half)
            eps = -(drho_half / rho_half) * dt
            rho = state.density * (2.0 - eps) / (2.0 + eps)
            return model.finish(state, pos, vel, rho, nbrs, params, t + dt)

        return model.init, step_fn, self.refresh(model, dt)


__all__ = ["Symplectic"]
