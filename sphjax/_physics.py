"""WCSPH rates: continuity, momentum, equation of state, and the density corrections.

Forms follow ``physics.md`` (Monaghan 1992/1994, Crespo et al. 2007, Fourtakas et al. 2019).
Pair sums use a dense neighbour list ``idx`` (N, K) whose padding entries equal N.
"""

from __future__ import annotations

import dataclasses
import math

import jax.numpy as jnp

from ._kernels import Kernel


@dataclasses.dataclass(frozen=True)
class SPHConstants:
    """Static constants of the SPH discretisation (hashable: safe as a static jit argument).

    h: smoothing length [m]; c0: reference speed of sound [m/s]; rho0 [kg/m^3]; gamma [-];
    b: Tait coefficient B = c0^2 rho0 / gamma [Pa]; gravity [m/s^2]; alpha: artificial
    viscosity [-]; nu: laminar viscosity [m^2/s]; delta: density diffusion [-]; xsph: XSPH
    epsilon [-]; shepard_every: Shepard filter interval [steps] (0 = off).
    """

    kernel: Kernel
    h: float
    c0: float
    rho0: float
    gamma: float
    gravity: float
    alpha: float
    nu: float
    delta: float
    xsph: float
    shepard_every: int

    @property
    def b(self) -> float:
        return self.c0**2 * self.rho0 / self.gamma

    @property
    def eta2(self) -> float:
        return 0.01 * self.h**2

    @property
    def support(self) -> float:
        return self.kernel.support * self.h


def pressure(density, const: SPHConstants):
    """Tait equation of state P = B ((rho/rho0)^gamma - 1) [Pa]."""
    return const.b * ((density / const.rho0) ** const.gamma - 1.0)


def sound_speed(density, const: SPHConstants):
    """Local speed of sound c = c0 (rho/rho0)^((gamma-1)/2) [m/s]."""
    return const.c0 * (density / const.rho0) ** (0.5 * (const.gamma - 1.0))


class _Pairs:
    """Neighbour quantities of a dense list, gathered in one pass.

    The per-particle columns a pair term needs are packed into one (N, F) array and gathered
    once as (N, K, F): one row gather instead of one per field (a large win on CPU and GPU).
    ``col(name)`` gives the neighbours' column (N, K), ``own(name)`` the particle's (N, 1).
    """

    def __init__(self, position, idx, active, is_fluid, support, **fields):
        n = position.shape[0]
        names = ["x", "z", "active", "fluid", *fields]
        cols = [
            position[:, 0],
            position[:, 1],
            active.astype(position.dtype),
            is_fluid.astype(position.dtype),
            *fields.values(),
        ]
        self._index = {name: i for i, name in enumerate(names)}
        self._own = jnp.stack(cols, axis=1)
        valid = idx < n
        j = jnp.where(valid, idx, 0)
        self._nb = self._own[j]  # (N, K, F)
        r_ab = position[:, None, :] - self._nb[..., 0:2]
        r2 = jnp.sum(r_ab * r_ab, axis=-1)
        nb_active = self.col("active") > 0.5
        self.nb_fluid = self.col("fluid") > 0.5
        valid = valid & active[:, None] & nb_active & (r2 < support**2)
        # Boundary particles interact with fluid only (dynamic boundary condition).
        valid = valid & (is_fluid[:, None] | self.nb_fluid)
        self.valid, self.r_ab = valid, r_ab
        self.r2 = jnp.where(valid, r2, support**2)
        self.r = jnp.sqrt(self.r2)

    def col(self, name):
        return self._nb[..., self._index[name]]

    def own(self, name):
        return self._own[:, self._index[name]][:, None]


def compute_rates(position, velocity, density, idx, active, mass, is_fluid, const, hydro_z=None):
    """Rates of change for every particle.

    position (N, 2) [m], velocity (N, 2) [m/s], density (N,) [kg/m^3], idx (N, K) neighbour
    indices, active (N,) bool, mass (N,) [kg/m], is_fluid (N,) bool (static NumPy).
    Returns (acceleration, density_rate, drift); boundary and inactive particles get zero
    acceleration and drift.
    """
    is_fluid = jnp.asarray(is_fluid)
    p = pressure(density, const)
    fields = {
        "u": velocity[:, 0],
        "w": velocity[:, 1],
        "rho": density,
        "m": mass,
        "p_rho2": p / density**2,
    }
    if const.alpha > 0.0:
        fields["c"] = sound_speed(density, const)
    if const.delta > 0.0 and hydro_z is not None:
        fields["rho_h"] = hydro_z(position[:, 1])
    pairs = _Pairs(position, idx, active, is_fluid, const.support, **fields)
    valid, r_ab, r2 = pairs.valid, pairs.r_ab, pairs.r2
    f = jnp.where(valid, const.kernel.grad_factor(pairs.r, const.h), 0.0)  # (dW/dr)/r
    m_b = pairs.col("m")
    rho_a, rho_b = density[:, None], pairs.col("rho")
    v_ab = velocity[:, None, :] - jnp.stack([pairs.col("u"), pairs.col("w")], axis=-1)
    vr = jnp.sum(v_ab * r_ab, axis=-1)
    rdotgrad = r2 * f  # r_ab . grad_a W_ab

    # Continuity.
    density_rate = jnp.sum(m_b * vr * f, axis=1)
    # Density diffusion (delta-SPH) between fluid particles, with the hydrostatic part of the
    # density difference removed (Fourtakas et al. 2019) so that it does not drive the rest state.
    if const.delta > 0.0:
        fluid_pair = is_fluid[:, None] & pairs.nb_fluid
        drho = rho_b - rho_a
        if hydro_z is not None:
            drho = drho - (pairs.col("rho_h") - pairs.own("rho_h"))
        # Laplacian form: 2 (rho_b - rho_a) (r_ba . grad_a W) / (r^2 + eta^2), positive when
        # rho_b > rho_a (physics.md writes r_ab with the opposite sign convention).
        psi = jnp.where(fluid_pair, 2.0 * drho * (-rdotgrad) / (r2 + const.eta2), 0.0)
        density_rate = density_rate + const.delta * const.h * const.c0 * jnp.sum(
            psi * m_b / rho_b, axis=1
        )

    # Momentum: pressure and Monaghan artificial viscosity.
    coef = pairs.own("p_rho2") + pairs.col("p_rho2")
    if const.alpha > 0.0:
        c_ab = 0.5 * (pairs.own("c") + pairs.col("c"))
        rho_ab = 0.5 * (rho_a + rho_b)
        mu = const.h * vr / (r2 + const.eta2)
        coef = coef + jnp.where(vr < 0.0, -const.alpha * c_ab * mu / rho_ab, 0.0)
    acc = -jnp.sum((m_b * coef * f)[..., None] * r_ab, axis=1)
    if const.nu > 0.0:  # laminar viscosity (Lo & Shao 2002)
        lam = m_b * 4.0 * const.nu * rdotgrad / ((rho_a + rho_b) * (r2 + const.eta2))
        acc = acc + jnp.sum(lam[..., None] * v_ab, axis=1)
    moving = is_fluid & active
    gravity = jnp.array([0.0, -const.gravity], acc.dtype)
    acc = jnp.where(moving[:, None], acc + gravity, 0.0)

    drift = jnp.zeros_like(velocity)
    if const.xsph > 0.0:
        fluid_pair = is_fluid[:, None] & pairs.nb_fluid
        w = jnp.where(valid & fluid_pair, const.kernel.w(pairs.r, const.h), 0.0)
        drift = -const.xsph * jnp.sum((m_b * w / (0.5 * (rho_a + rho_b)))[..., None] * v_ab, 1)
        drift = jnp.where(moving[:, None], drift, 0.0)
    return acc, density_rate, drift


def shepard_filter(position, density, idx, active, mass, is_fluid, const):
    """Shepard-filtered density of fluid particles [kg/m^3] (SPHysics, every ~30 steps).

    rho_a = sum_b m_b W_ab / sum_b (m_b / rho_b) W_ab, self-contribution included.
    """
    is_fluid = jnp.asarray(is_fluid)
    pairs = _Pairs(position, idx, active, is_fluid, const.support, m=mass, vol=mass / density)
    w = jnp.where(pairs.valid, const.kernel.w(pairs.r, const.h), 0.0)
    w0 = const.kernel.w(jnp.zeros((), position.dtype), const.h)
    num = jnp.sum(pairs.col("m") * w, axis=1) + mass * w0
    den = jnp.sum(pairs.col("vol") * w, axis=1) + mass / density * w0
    filtered = num / den
    return jnp.where(jnp.asarray(is_fluid) & active, filtered, density)


def make_hydrostatic_density(const: SPHConstants):
    """Function z [m] -> hydrostatic density [kg/m^3] below the still-water level z = 0."""

    def rho_h(z):
        p = const.rho0 * const.gravity * jnp.maximum(-z, 0.0)
        return const.rho0 * (1.0 + p / const.b) ** (1.0 / const.gamma)

    return rho_h


def constants_from_case(case) -> SPHConstants:
    """SPH constants resolved from a case's [solver] and [tank] sections."""
    from ._kernels import get_kernel

    s = case.solver
    return SPHConstants(
        kernel=get_kernel(s.kernel),
        h=s.h_factor * case.tank.dp,
        c0=s.sound_speed_coefficient * math.sqrt(s.gravity * case.tank.depth),
        rho0=s.rho0,
        gamma=s.gamma,
        gravity=s.gravity,
        alpha=s.artificial_viscosity,
        nu=s.laminar_viscosity,
        delta=s.density_diffusion,
        xsph=s.xsph,
        shepard_every=s.shepard_every,
    )


def stable_time_step(const: SPHConstants, cfl: float, max_speed: float = 0.0) -> float:
    """Fixed time step [s] from the Monaghan & Kos (1999) bound at rest (physics.md).

    dt = CFL min( sqrt(h / g), h / (c0 + max_speed) ); ``max_speed`` [m/s] is an allowance for
    the flow speed in the viscous (mu) term.
    """
    dt_force = math.sqrt(const.h / const.gravity)
    dt_cv = const.h / (const.c0 + max_speed)
    return cfl * min(dt_force, dt_cv)


__all__ = [
    "SPHConstants",
    "compute_rates",
    "constants_from_case",
    "make_hydrostatic_density",
    "pressure",
    "shepard_filter",
    "sound_speed",
    "stable_time_step",
]
