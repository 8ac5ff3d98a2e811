"""Particle state and the symplectic (position-Verlet) time step of SPHysics / DualSPHysics.

``init_fn, step_fn, refresh_fn = symplectic(layout, const, dt, search)`` in the style of
jax-md: the state is a frozen PyTree dataclass that caches the rates at its own time level, so
each step evaluates the rates once at the half step and once at the new time level (the latter
is the next step's predictor input). ``_Flume`` holds what a step needs of the layout.
"""

from __future__ import annotations

import dataclasses
from functools import partial

import jax
import jax.numpy as jnp
from jax.ad_checkpoint import checkpoint_name

from ._adjoint import RATES_NAME
from ._boundary import adami_wall_density
from ._geometry import FLUID, PADDLE, Layout
from ._physics import (
    Execution,
    SPHConstants,
    compute_rates,
    make_hydrostatic_density,
    shepard_filter,
)
from ._wavemaker import FIRST_ORDER, PaddleLaw, WavemakerParams, paddle_acceleration, paddle_motion

OK, NAN, DENSITY, ESCAPED = 0, 1, 2, 3
STATUS_MESSAGES = {
    OK: "ok",
    NAN: "non-finite position, velocity or density (NaN/Inf)",
    DENSITY: "runaway density: |rho/rho0 - 1| exceeded solver.max_density_deviation",
    ESCAPED: (
        "fluid particles escaping: the fraction that left the domain (through a wall, the bed "
        "or over the top) exceeded solver.max_escaped_fraction"
    ),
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
        "previous",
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
    which it failed (-1 if none); previous: (velocity, density) one step earlier, kept by the
    Verlet scheme (None for the symplectic one).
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
    previous: tuple | None = None

    def replace(self, **kw) -> SPHState:
        return dataclasses.replace(self, **kw)


class _Flume:
    """What a time step needs of one layout: boundary kinematics, rates, escape, filter,
    health and the initial state (a plain closure holder, not a PyTree)."""

    def __init__(
        self,
        layout: Layout,
        const: SPHConstants,
        search,
        max_dev: float,
        dtype,
        dt,
        keep_previous=False,
        max_escaped_fraction: float = 0.01,
        rates_fn=compute_rates,
        paddle_law: PaddleLaw = FIRST_ORDER,
        execution: Execution | None = None,
    ):
        self.rates_fn, self.execution = rates_fn, execution
        self.paddle_law = paddle_law
        self.const, self.search, self.dtype, self.max_dev = const, search, dtype, max_dev
        # Fluid particles allowed to leave the domain before the run counts as failed.
        self.max_escaped = int(max_escaped_fraction * layout.n_fluid)
        self.dt = jnp.asarray(dt, dtype)
        self.keep_previous = keep_previous
        self.is_fluid = layout.kind == FLUID
        self.is_fluid_j = jnp.asarray(self.is_fluid)
        self.is_paddle = jnp.asarray(layout.kind == PADDLE)
        self.n_fluid = layout.n_fluid
        self.mass = jnp.asarray(layout.mass, dtype)
        self.position0 = jnp.asarray(layout.position, dtype)
        n_fluid = layout.n_fluid
        self.graveyard = (
            jnp.zeros_like(self.position0).at[:n_fluid].set(jnp.asarray(layout.graveyard, dtype))
        )
        self.density0 = jnp.asarray(layout.density, dtype)
        self.lo = jnp.asarray(layout.domain_lo, dtype)
        self.hi = jnp.asarray(layout.domain_hi, dtype)
        self.rho_h = make_hydrostatic_density(const) if const.delta > 0 else None

    def impose(self, position, velocity, density, params, t):
        """Impose wall/paddle kinematics at time t; boundary density never drops below rho0."""
        x, v = paddle_motion(params, t, self.paddle_law)
        zero = jnp.zeros_like(x)
        pos_b = self.position0 + jnp.where(self.is_paddle[:, None], jnp.stack([x, zero]), 0.0)
        vel_b = jnp.where(self.is_paddle[:, None], jnp.stack([v, zero]), 0.0)
        fluid = self.is_fluid_j[:, None]
        position = jnp.where(fluid, position, pos_b)
        velocity = jnp.where(fluid, velocity, vel_b)
        density = jnp.where(self.is_fluid_j, density, jnp.maximum(density, self.const.rho0))
        return position, velocity, density

    def rates(self, position, velocity, density, nbrs, active, params, t):
        """(acceleration, density_rate, drift, density) at time t [s]; the density returned
        has the boundary particles' set by ``solver.boundary`` = "adami" (else unchanged)."""
        if self.const.boundary == "adami":
            a_p = paddle_acceleration(params, t, self.paddle_law)
            zero = jnp.zeros_like(a_p)
            on_paddle = self.is_paddle[self.n_fluid :, None]  # boundary rows follow the fluid
            wall_acc = jnp.where(on_paddle, jnp.stack([a_p, zero]), 0.0)
            density = adami_wall_density(
                position, density, nbrs.idx, active, self.is_fluid, wall_acc.astype(self.dtype),
                self.n_fluid, self.const,
            )  # fmt: skip
        acc, drho, drift = self.rates_fn(
            position, velocity, density, nbrs.idx, active, self.mass, self.is_fluid,
            self.const, self.rho_h, self.execution,
        )  # fmt: skip
        if self.const.boundary == "adami":  # set at each evaluation, not integrated
            drho = jnp.where(self.is_fluid_j, drho, 0.0)
        # Named so that a rematerialised step can keep them (``_rollout.SAVED_IN_STEP``).
        acc, drho, drift = checkpoint_name((acc, drho, drift), RATES_NAME)
        return acc, drho, drift, density

    def park_escaped(self, pos, vel, rho, active):
        """Fluid particles outside the domain go to the graveyard, inactive, at rest."""
        inside = jnp.all((pos >= self.lo) & (pos <= self.hi), axis=1)
        active = active & (inside | ~self.is_fluid_j)
        pos = jnp.where(active[:, None], pos, self.graveyard)
        vel = jnp.where(active[:, None], vel, 0.0)
        rho = jnp.where(active, rho, self.density0)
        return pos, vel, rho, active

    def filter_density(self, step, pos, rho, nbrs, active):
        """The Shepard filter every ``shepard_every`` steps (if enabled)."""
        if self.const.shepard_every <= 0:
            return rho
        return jax.lax.cond(
            step % self.const.shepard_every == 0,
            lambda r: shepard_filter(
                pos, r, nbrs.idx, active, self.mass, self.is_fluid, self.const, self.execution
            ),
            lambda r: r,
            rho,
        )

    def health(self, state: SPHState, step, pos, vel, rho, active):
        """(status, fail_step): the first failure is kept with its step."""
        finite = (
            jnp.all(jnp.isfinite(pos)) & jnp.all(jnp.isfinite(vel)) & jnp.all(jnp.isfinite(rho))
        )
        fluid = active & self.is_fluid_j
        dev = jnp.max(jnp.where(fluid, jnp.abs(rho / self.const.rho0 - 1.0), 0.0))
        escaped = jnp.sum(self.is_fluid_j & ~active)
        code = jnp.where(escaped > self.max_escaped, ESCAPED, OK)
        code = jnp.where(~finite, NAN, jnp.where(dev > self.max_dev, DENSITY, code))
        first = (state.status == OK) & (code != OK)
        status = jnp.where(first, code, state.status).astype(jnp.int32)
        fail_step = jnp.where(first, step, state.fail_step).astype(jnp.int32)
        return status, fail_step

    def finish_step(self, state: SPHState, pos, vel, rho, nbrs, params, t_new, previous=None):
        """The common end of a step at time t_new [s]: boundaries imposed, escaped particles
        parked, list updated, density filtered, rates cached, health checked."""
        pos, vel, rho = self.impose(pos, vel, rho, params, t_new)
        pos, vel, rho, active = self.park_escaped(pos, vel, rho, state.active)
        nbrs = self.search.update(pos, nbrs)
        step = state.step + 1
        rho = self.filter_density(step, pos, rho, nbrs, active)
        acc, drho, drift, rho = self.rates(pos, vel, rho, nbrs, active, params, t_new)
        status, fail_step = self.health(state, step, pos, vel, rho, active)
        new = SPHState(pos, vel, rho, acc, drho, drift, active, step, status, fail_step, previous)
        return new, nbrs

    def init_fn(self, nbrs, params: WavemakerParams) -> SPHState:
        zero_t = jnp.zeros((), self.dtype)
        pos, vel, rho = self.impose(
            self.position0, jnp.zeros_like(self.position0), self.density0, params, zero_t
        )
        active = jnp.ones(pos.shape[0], bool)
        acc, drho, drift, rho = self.rates(pos, vel, rho, nbrs, active, params, zero_t)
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
            previous=(vel, rho) if self.keep_previous else None,
        )

    def refresh_fn(self, state: SPHState, nbrs, params: WavemakerParams) -> SPHState:
        """Recompute the cached rates of ``state`` with the neighbour list ``nbrs``."""
        t = state.step.astype(self.dtype) * self.dt
        acc, drho, drift, rho = self.rates(
            state.position, state.velocity, state.density, nbrs, state.active, params, t
        )
        return state.replace(acceleration=acc, density_rate=drho, drift=drift, density=rho)


def symplectic(
    layout: Layout,
    const: SPHConstants,
    dt: float,
    search,
    max_density_deviation: float = 0.3,
    dtype=jnp.float32,
    max_escaped_fraction: float = 0.01,
    rates_fn=compute_rates,
    paddle_law: PaddleLaw = FIRST_ORDER,
    execution: Execution | None = None,
):
    """Build ``(init_fn, step_fn, refresh_fn)``: the symplectic step of SPHysics/DualSPHysics.

    init_fn(nbrs, params) -> SPHState at rest with hydrostatic density and cached rates.
    step_fn(state, nbrs, params) -> (state, nbrs): one step of ``dt`` [s]; two rate
    evaluations (at n + 1/2, and at n + 1 for the next predictor), second order.
    refresh_fn(state, nbrs, params) -> state with its cached rates recomputed (after
    re-allocation). rates_fn: ``compute_rates`` or a function with its signature and values
    (``sphjax._adjoint.pair_symmetric_rates``: another reverse-mode rule). paddle_law: the
    paddle's static motion law (``sphjax.PaddleLaw``; default first order).
    """
    f = _Flume(
        layout, const, search, max_density_deviation, dtype, dt,
        max_escaped_fraction=max_escaped_fraction, rates_fn=rates_fn, paddle_law=paddle_law,
        execution=execution,
    )  # fmt: skip
    dt = f.dt

    def step_fn(state: SPHState, nbrs, params: WavemakerParams):
        t = state.step.astype(dtype) * dt
        half = 0.5 * dt
        # Predictor to n + 1/2.
        pos_h = state.position + half * (state.velocity + state.drift)
        vel_h = state.velocity + half * state.acceleration
        rho_h = state.density + half * state.density_rate
        pos_h, vel_h, rho_h = f.impose(pos_h, vel_h, rho_h, params, t + half)
        nbrs = search.update(pos_h, nbrs)
        acc_h, drho_h, drift_h, _ = f.rates(
            pos_h, vel_h, rho_h, nbrs, state.active, params, t + half
        )
        # Corrector to n + 1.
        vel = state.velocity + dt * acc_h
        pos = state.position + dt * (0.5 * (vel + state.velocity) + drift_h)
        eps = -(drho_h / rho_h) * dt
        rho = state.density * (2.0 - eps) / (2.0 + eps)
        return f.finish_step(state, pos, vel, rho, nbrs, params, t + dt)

    return f.init_fn, step_fn, f.refresh_fn


def verlet(
    layout: Layout,
    const: SPHConstants,
    dt: float,
    search,
    max_density_deviation: float = 0.3,
    dtype=jnp.float32,
    max_escaped_fraction: float = 0.01,
    euler_every: int = 40,
    rates_fn=compute_rates,
    paddle_law: PaddleLaw = FIRST_ORDER,
    execution: Execution | None = None,
):
    """Build ``(init_fn, step_fn, refresh_fn)``: the Verlet scheme of DualSPHysics.

    One rate evaluation per step (half the work of :func:`symplectic`)::

        v(n+1) = v(n-1) + 2 dt F(n);  rho(n+1) = rho(n-1) + 2 dt D(n)
        r(n+1) = r(n) + dt (v(n) + drift(n)) + dt^2 / 2 F(n)

    with the rates F, D, drift at level n, and every ``euler_every`` steps (and the first) an
    Euler step v(n+1) = v(n) + dt F(n), rho(n+1) = rho(n) + dt D(n) that keeps the even and
    odd steps from drifting apart (Monaghan 1994; DualSPHysics' ``VerletSteps`` = 40).
    rates_fn, paddle_law, execution: as for :func:`symplectic`.
    """
    f = _Flume(
        layout, const, search, max_density_deviation, dtype, dt, keep_previous=True,
        max_escaped_fraction=max_escaped_fraction, rates_fn=rates_fn, paddle_law=paddle_law,
        execution=execution,
    )  # fmt: skip
    dt = f.dt

    def step_fn(state: SPHState, nbrs, params: WavemakerParams):
        t = state.step.astype(dtype) * dt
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
        return f.finish_step(state, pos, vel, rho, nbrs, params, t + dt, previous)

    return f.init_fn, step_fn, f.refresh_fn


INTEGRATORS = {"symplectic": symplectic, "verlet": verlet}


__all__ = ["INTEGRATORS", "SPHState", "STATUS_MESSAGES", "symplectic", "verlet"]
