"""Particle state and the symplectic (position-Verlet) time step of SPHysics / DualSPHysics.

``init_fn, step_fn = symplectic(layout, const, dt, search)`` in the style of jax-md: the state
is a frozen PyTree dataclass that caches the rates at its own time level, so each step
evaluates the rates once at the half step and once at the new time level (the latter is the
next step's predictor input).
"""

from __future__ import annotations

import dataclasses
from functools import partial

import jax
import jax.numpy as jnp

from ._geometry import FLUID, PADDLE, Layout
from ._physics import (
    SPHConstants,
    compute_rates,
    make_hydrostatic_density,
    shepard_filter,
)
from ._wavemaker import WavemakerParams, paddle_motion

OK, NAN, DENSITY = 0, 1, 2
STATUS_MESSAGES = {
    OK: "ok",
    NAN: "non-finite position, velocity or density (NaN/Inf)",
    DENSITY: "runaway density: |rho/rho0 - 1| exceeded solver.max_density_deviation",
}


@partial(
    jax.tree_util.register_dataclass,
    data_fields=[
        "position",
        "velocity",
        "density",
        "acceleration",
        "density_rate",
        "drift",
        "active",
        "step",
        "status",
        "fail_step",
    ],
    meta_fields=[],
)
@dataclasses.dataclass(frozen=True)
class SPHState:
    """Particle state at one time level (a PyTree).

    position (N, 2) [m]; velocity (N, 2) [m/s]; density (N,) [kg/m^3];
    acceleration (N, 2) [m/s^2], density_rate (N,) [kg/m^3/s], drift (N, 2) [m/s]: the rates at
    this time level, cached for the next predictor; active (N,) bool: False for fluid particles
    that left the domain (parked in the graveyard); step: step count (time = step * dt);
    status: 0 ok, else the first failure code (see ``STATUS_MESSAGES``); fail_step: step at
    which it failed (-1 if none).
    """

    position: jnp.ndarray
    velocity: jnp.ndarray
    density: jnp.ndarray
    acceleration: jnp.ndarray
    density_rate: jnp.ndarray
    drift: jnp.ndarray
    active: jnp.ndarray
    step: jnp.ndarray
    status: jnp.ndarray
    fail_step: jnp.ndarray

    def replace(self, **kw) -> SPHState:
        return dataclasses.replace(self, **kw)


def symplectic(
    layout: Layout,
    const: SPHConstants,
    dt: float,
    search,
    max_density_deviation: float = 0.3,
    dtype=jnp.float32,
):
    """Build ``(init_fn, step_fn, refresh_fn)`` for a flume layout.

    init_fn(nbrs, params) -> SPHState at rest with hydrostatic density and cached rates.
    step_fn(state, nbrs, params) -> (state, nbrs): one symplectic step of ``dt`` [s].
    refresh_fn(state, nbrs) -> state with its cached rates recomputed (after re-allocation).
    """
    is_fluid = layout.kind == FLUID
    is_paddle = jnp.asarray(layout.kind == PADDLE)
    is_fluid_j = jnp.asarray(is_fluid)
    mass = jnp.asarray(layout.mass, dtype)
    position0 = jnp.asarray(layout.position, dtype)
    n_fluid = layout.n_fluid
    graveyard = jnp.zeros_like(position0).at[:n_fluid].set(jnp.asarray(layout.graveyard, dtype))
    density0 = jnp.asarray(layout.density, dtype)
    lo = jnp.asarray(layout.domain_lo, dtype)
    hi = jnp.asarray(layout.domain_hi, dtype)
    rho_h = make_hydrostatic_density(const) if const.delta > 0 else None
    dt = jnp.asarray(dt, dtype)

    def boundary_kinematics(params, t):
        x, v = paddle_motion(params, t)
        zero = jnp.zeros_like(x)
        pos = position0 + jnp.where(is_paddle[:, None], jnp.stack([x, zero]), 0.0)
        vel = jnp.where(is_paddle[:, None], jnp.stack([v, zero]), 0.0)
        return pos, vel

    def impose(position, velocity, density, params, t):
        """Impose wall/paddle kinematics; boundary density never drops below rho0."""
        pos_b, vel_b = boundary_kinematics(params, t)
        fluid = is_fluid_j[:, None]
        position = jnp.where(fluid, position, pos_b)
        velocity = jnp.where(fluid, velocity, vel_b)
        density = jnp.where(is_fluid_j, density, jnp.maximum(density, const.rho0))
        return position, velocity, density

    def rates(position, velocity, density, nbrs, active):
        return compute_rates(
            position, velocity, density, nbrs.idx, active, mass, is_fluid, const, rho_h
        )

    def init_fn(nbrs, params: WavemakerParams) -> SPHState:
        zero_t = jnp.zeros((), dtype)
        pos, vel, rho = impose(position0, jnp.zeros_like(position0), density0, params, zero_t)
        active = jnp.ones(pos.shape[0], bool)
        acc, drho, drift = rates(pos, vel, rho, nbrs, active)
        return SPHState(
            position=pos,
            velocity=vel,
            density=rho,
            acceleration=acc,
            density_rate=drho,
            drift=drift,
            active=active,
            step=jnp.zeros((), jnp.int32),
            status=jnp.zeros((), jnp.int32),
            fail_step=jnp.full((), -1, jnp.int32),
        )

    def step_fn(state: SPHState, nbrs, params: WavemakerParams):
        t = state.step.astype(dtype) * dt
        half = 0.5 * dt
        # Predictor to n + 1/2.
        pos_h = state.position + half * (state.velocity + state.drift)
        vel_h = state.velocity + half * state.acceleration
        rho_h_ = state.density + half * state.density_rate
        pos_h, vel_h, rho_h_ = impose(pos_h, vel_h, rho_h_, params, t + half)
        nbrs = search.update(pos_h, nbrs)
        acc_h, drho_h, drift_h = rates(pos_h, vel_h, rho_h_, nbrs, state.active)
        # Corrector to n + 1.
        vel = state.velocity + dt * acc_h
        pos = state.position + dt * (0.5 * (vel + state.velocity) + drift_h)
        eps = -(drho_h / rho_h_) * dt
        rho = state.density * (2.0 - eps) / (2.0 + eps)
        pos, vel, rho = impose(pos, vel, rho, params, t + dt)
        # Fluid particles that left the domain are parked in the graveyard, inactive.
        inside = jnp.all((pos >= lo) & (pos <= hi), axis=1)
        active = state.active & (inside | ~is_fluid_j)
        pos = jnp.where(active[:, None], pos, graveyard)
        vel = jnp.where(active[:, None], vel, 0.0)
        rho = jnp.where(active, rho, density0)
        nbrs = search.update(pos, nbrs)
        step = state.step + 1
        if const.shepard_every > 0:
            rho = jax.lax.cond(
                step % const.shepard_every == 0,
                lambda r: shepard_filter(pos, r, nbrs.idx, active, mass, is_fluid, const),
                lambda r: r,
                rho,
            )
        acc, drho, drift = rates(pos, vel, rho, nbrs, active)
        # Health: the first failure is kept with its step.
        finite = (
            jnp.all(jnp.isfinite(pos)) & jnp.all(jnp.isfinite(vel)) & jnp.all(jnp.isfinite(rho))
        )
        dev = jnp.max(jnp.where(active & is_fluid_j, jnp.abs(rho / const.rho0 - 1.0), 0.0))
        code = jnp.where(~finite, NAN, jnp.where(dev > max_density_deviation, DENSITY, OK))
        first = (state.status == OK) & (code != OK)
        status = jnp.where(first, code, state.status).astype(jnp.int32)
        fail_step = jnp.where(first, step, state.fail_step).astype(jnp.int32)
        new = SPHState(pos, vel, rho, acc, drho, drift, active, step, status, fail_step)
        return new, nbrs

    def refresh_fn(state: SPHState, nbrs) -> SPHState:
        """Recompute the cached rates of ``state`` with the neighbour list ``nbrs``."""
        acc, drho, drift = rates(state.position, state.velocity, state.density, nbrs, state.active)
        return state.replace(acceleration=acc, density_rate=drho, drift=drift)

    return init_fn, step_fn, refresh_fn


__all__ = ["SPHState", "STATUS_MESSAGES", "symplectic"]
