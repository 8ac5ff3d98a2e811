"""WCSPH rates: continuity, momentum, equation of state, and the density corrections.

Forms follow ``physics.md`` (Monaghan 1992/1994, Crespo et al. 2007, Fourtakas et al. 2019).
Pair sums use a dense neighbour list ``idx`` (N, K) whose padding entries equal N.
"""

from __future__ import annotations

import dataclasses
import math
from functools import partial

import jax
import jax.numpy as jnp

from ._boundary import BOUNDARY_SCHEMES, DYNAMIC, BoundaryScheme
from ._kernels import Kernel
from ._parallel import row_sharded


@dataclasses.dataclass(frozen=True)
class SPHConstants:
    """Static constants of the SPH discretisation (hashable: safe as a static jit argument).

    h: smoothing length [m]; c0: reference speed of sound [m/s]; rho0 [kg/m^3]; gamma [-];
    b: Tait coefficient B = c0^2 rho0 / gamma [Pa]; gravity [m/s^2]; alpha: artificial
    viscosity [-]; nu: laminar viscosity [m^2/s]; delta: density diffusion [-]; xsph: XSPH
    epsilon [-]; shifting: particle-shifting coefficient A [-] (0 = off); shepard_every:
    Shepard filter interval [steps] (0 = off); boundary: the wall boundary scheme, a
    ``sphjax._boundary.BoundaryScheme`` (frozen, hashable; default dynamic); pair_block:
    particles per block of the pair sums (0 = all at once, ``AUTO_BLOCK`` = chosen from the
    neighbour-list capacity, see ``resolve_pair_block``); row_devices: local devices the
    rows of the pair sums are split over (``sphjax._parallel``; 1 = no split; "auto" is
    resolved by ``sphjax._simulate.prepare``, which knows the particle count).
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
    pair_block: int = 0
    shifting: float = 0.0
    boundary: BoundaryScheme = DYNAMIC
    row_devices: int = 1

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
    gamma = int(const.gamma) if float(const.gamma).is_integer() else const.gamma
    return const.b * ((density / const.rho0) ** gamma - 1.0)


def specific_elastic_energy(density, const: SPHConstants):
    """Elastic energy per unit mass e(rho) = int_rho0^rho p(s) / s^2 ds [J/kg] of the Tait
    equation, written so that float32 keeps its precision near rho0:
    (B / rho0) ((x^(gamma-1) - 1) / (gamma - 1) + 1 / x - 1), x = rho / rho0; about
    c0^2 (x - 1)^2 / 2 near rho0."""
    gamma, x1 = const.gamma, density / const.rho0 - 1.0
    if gamma == 1.0:
        power_term = jnp.log1p(x1)
    else:
        power_term = jnp.expm1((gamma - 1.0) * jnp.log1p(x1)) / (gamma - 1.0)
    return const.b / const.rho0 * (power_term - x1 / (1.0 + x1))


def sound_speed(density, const: SPHConstants):
    """Local speed of sound c = c0 (rho/rho0)^((gamma-1)/2) [m/s]."""
    exponent = 0.5 * (const.gamma - 1.0)
    if float(exponent).is_integer():  # gamma = 7: a cube, not a general power
        exponent = int(exponent)
    return const.c0 * (density / const.rho0) ** exponent


class _Pairs:
    """Neighbour quantities of a dense list for one block of particles, gathered in one pass.

    ``table`` (N, F) holds every particle's columns (named by ``index``, see ``_table``);
    ``rows`` (B, F) are the rows of the block's own particles and ``idx`` (B, K) their
    neighbour indices (padding entries equal N). The neighbours' columns are gathered once as
    (B, K, F): one row gather instead of one per field. ``col(name)`` gives the neighbours'
    column (B, K), ``own(name)`` the particles' own (B, 1); "m" is the mass [kg/m].
    """

    def __init__(self, table, index, rows, idx, support):
        n = table.shape[0]
        self._index, self._rows = index, rows
        valid = idx < n
        self._nb = table[jnp.where(valid, idx, 0)]  # (B, K, F)
        r_ab = jnp.stack([self.own("x") - self.col("x"), self.own("z") - self.col("z")], -1)
        r2 = jnp.sum(r_ab * r_ab, axis=-1)
        # The mass column carries the flags in its sign (see ``_table``).
        own_code, nb_code = self._own("m"), self._col("m")
        self.own_fluid, self.nb_fluid = own_code > 0.0, nb_code > 0.0
        self.own_active = own_code != 0.0
        valid = valid & self.own_active & (nb_code != 0.0) & (r2 < support**2)
        # Boundary particles interact with fluid only (dynamic boundary condition).
        valid = valid & (self.own_fluid | self.nb_fluid)
        self.valid, self.r_ab = valid, r_ab
        self.r2 = jnp.where(valid, r2, support**2)
        self.r = jnp.sqrt(self.r2)

    def _col(self, name):
        return self._nb[..., self._index[name]]

    def _own(self, name):
        return self._rows[:, self._index[name]][:, None]

    def col(self, name):
        value = self._col(name)
        return jnp.abs(value) if name == "m" else value

    def own(self, name):
        value = self._own(name)
        return jnp.abs(value) if name == "m" else value


def _table(position, active, is_fluid, mass, **fields):
    """The (N, F) column table of every particle and its column index.

    Columns x, z [m], m and ``fields``. The flags ride in the mass column, which saves a
    gathered column per pair: m for an active fluid particle, -m for an active boundary
    particle, 0 for an inactive one (masses are positive; an inactive particle's pairs are
    all invalid, so its mass is never read). ``_Pairs.col("m")`` gives the mass back.
    """
    fluid = jnp.asarray(is_fluid)
    code = jnp.where(active, jnp.where(fluid, mass, -mass), 0.0).astype(position.dtype)
    cols = {"x": position[:, 0], "z": position[:, 1], "m": code, **fields}
    return jnp.stack(list(cols.values()), axis=1), {name: i for i, name in enumerate(cols)}


def _blocked(body, table, idx, block: int, devices: int = 1):
    """``body(table, rows, idx_rows)`` over blocks of ``block`` particles (``lax.map``; 0: one
    block), with the rows split over ``devices`` local devices (``sphjax._parallel``; 1: no
    split). ``body`` reads every particle's columns from its ``table`` argument.

    On a CPU a block's gathered neighbour data, (block, K, F), stays in cache, where the whole
    (N, K, F) array would not: 1.25x faster at 20k particles and 2x at 85k on 2 cores. The
    rows are padded to whole blocks (and devices) with copies of particle 0 that have no
    neighbours; their results are dropped.
    """
    n = table.shape[0]
    if not isinstance(table, jax.core.Tracer):
        devices = 1  # an eager call (outside jit) would compile a new split program each time
    per_device = -(-n // devices)
    if 0 < block < per_device:
        per_device = -(-per_device // block) * block
    else:
        block = 0
    if devices <= 1 and block == 0:
        return body(table, table, idx)
    total = per_device * devices
    rows = jnp.concatenate([table, jnp.broadcast_to(table[:1], (total - n, table.shape[1]))])
    idx = jnp.concatenate([idx, jnp.full((total - n, idx.shape[1]), n, idx.dtype)])
    local = partial(_map_blocks, body, block=block) if block else body
    if devices > 1:
        local = row_sharded(local, devices)
    out = local(table, rows, idx)
    return jax.tree.map(lambda a: a[:n], out)


def _map_blocks(body, table, rows, idx, block: int):
    """``body(table, rows, idx)`` over consecutive blocks of ``block`` rows (the row count is
    a multiple of ``block``)."""
    # Under reverse mode, each block's pair terms are recomputed in the backward pass rather
    # than stored for all blocks: the recomputation stays in cache, where the stored (N, K)
    # residuals of every pair term would stream through memory (the gradient of the rates
    # measured 1.5x faster at 6.9k particles on 2 cores; values are unchanged).
    n_blocks = rows.shape[0] // block
    out = jax.lax.map(
        lambda blk: jax.checkpoint(body)(table, *blk),
        (rows.reshape(n_blocks, block, -1), idx.reshape(n_blocks, block, -1)),
    )
    return jax.tree.map(lambda a: a.reshape((n_blocks * block,) + a.shape[2:]), out)


def rate_columns(position, velocity, density, const: SPHConstants, hydro_z=None) -> dict:
    """The per-particle columns the rate pair sums read besides position, mass and flags:
    u, w [m/s], rho [kg/m^3] and, with density diffusion and ``hydro_z``, the hydrostatic
    density rho_h [kg/m^3]."""
    columns = {"u": velocity[:, 0], "w": velocity[:, 1], "rho": density}
    if const.delta > 0.0 and hydro_z is not None:
        columns["rho_h"] = hydro_z(position[:, 1])
    return columns


def compute_rates(position, velocity, density, idx, active, mass, is_fluid, const, hydro_z=None):
    """Rates of change for every particle.

    position (N, 2) [m], velocity (N, 2) [m/s], density (N,) [kg/m^3], idx (N, K) neighbour
    indices, active (N,) bool, mass (N,) [kg/m], is_fluid (N,) bool (static NumPy).
    Returns (acceleration, density_rate, drift); boundary and inactive particles get zero
    acceleration and drift. The pair sums run in blocks of ``const.pair_block`` particles.
    """
    columns = rate_columns(position, velocity, density, const, hydro_z)
    table, index = _table(position, active, is_fluid, mass, **columns)

    def block_rates(table, rows, idx_rows):
        gravity = jnp.array([0.0, -const.gravity], table.dtype)
        pairs = _Pairs(table, index, rows, idx_rows, const.support)
        return _pair_rates(pairs, const, gravity, with_hydro=hydro_z is not None)

    block = resolve_pair_block(const.pair_block, idx.shape[1])
    return _blocked(block_rates, table, idx, block, const.row_devices)


def _pair_rates(pairs: _Pairs, const: SPHConstants, gravity, with_hydro: bool):
    """(acceleration, density_rate, drift) of one block's particles from their pairs."""
    valid, r_ab, r2 = pairs.valid, pairs.r_ab, pairs.r2
    f = jnp.where(valid, const.kernel.grad_factor(pairs.r, const.h), 0.0)  # (dW/dr)/r
    m_b = pairs.col("m")
    rho_a, rho_b = pairs.own("rho"), pairs.col("rho")
    v_ab = jnp.stack([pairs.own("u") - pairs.col("u"), pairs.own("w") - pairs.col("w")], -1)
    vr = jnp.sum(v_ab * r_ab, axis=-1)
    rdotgrad = r2 * f  # r_ab . grad_a W_ab
    fluid_pair = pairs.own_fluid & pairs.nb_fluid

    # Continuity.
    density_rate = jnp.sum(m_b * vr * f, axis=1)
    # Density diffusion (delta-SPH) between fluid particles, with the hydrostatic part of the
    # density difference removed (Fourtakas et al. 2019) so that it does not drive the rest state.
    if const.delta > 0.0:
        drho = rho_b - rho_a
        if with_hydro:
            drho = drho - (pairs.col("rho_h") - pairs.own("rho_h"))
        # Laplacian form: 2 (rho_b - rho_a) (r_ba . grad_a W) / (r^2 + eta^2), positive when
        # rho_b > rho_a (physics.md writes r_ab with the opposite sign convention).
        psi = jnp.where(fluid_pair, 2.0 * drho * (-rdotgrad) / (r2 + const.eta2), 0.0)
        density_rate = density_rate + const.delta * const.h * const.c0 * jnp.sum(
            psi * m_b / rho_b, axis=1
        )

    # Momentum: pressure, Monaghan artificial viscosity and laminar viscosity.
    acc = jnp.sum(pair_acceleration(r_ab, v_ab, r2, f, rho_a, rho_b, m_b, const), axis=1)
    moving = pairs.own_fluid[:, 0] & pairs.own_active[:, 0]
    acc = jnp.where(moving[:, None], acc + gravity, 0.0)

    drift = jnp.zeros_like(acc)
    if const.xsph > 0.0:
        w = jnp.where(valid & fluid_pair, const.kernel.w(pairs.r, const.h), 0.0)
        drift = -const.xsph * jnp.sum((m_b * w / (0.5 * (rho_a + rho_b)))[..., None] * v_ab, 1)
        drift = jnp.where(moving[:, None], drift, 0.0)
    if const.shifting > 0.0:
        drift = drift + jnp.where(moving[:, None], _shifting_velocity(pairs, f, const), 0.0)
    return acc, density_rate, drift


def pair_acceleration(r_ab, v_ab, r2, f, rho_a, rho_b, m_b, const: SPHConstants):
    """Acceleration of particle a due to particle b, (..., 2) [m/s^2], without gravity.

    r_ab = r_a - r_b (..., 2) [m]; v_ab (..., 2) [m/s]; r2 = |r_ab|^2 [m^2]; f = (dW/dr)/r of
    the pair (0 outside the support) [1/m^4]; rho_a, rho_b [kg/m^3]; m_b [kg/m]. Pressure and
    Monaghan artificial viscosity (on approaching pairs), plus the laminar viscosity of Lo &
    Shao (2002) when ``const.nu`` > 0. m_a times it is minus m_b times the reverse pair's, so
    summed over the pairs of two sets of particles it gives the force between them.
    """
    vr = jnp.sum(v_ab * r_ab, axis=-1)
    coef = pressure(rho_a, const) / rho_a**2 + pressure(rho_b, const) / rho_b**2
    if const.alpha > 0.0:
        c_ab = 0.5 * (sound_speed(rho_a, const) + sound_speed(rho_b, const))
        rho_ab = 0.5 * (rho_a + rho_b)
        mu = const.h * vr / (r2 + const.eta2)
        coef = coef + jnp.where(vr < 0.0, -const.alpha * c_ab * mu / rho_ab, 0.0)
    acc = -(m_b * coef * f)[..., None] * r_ab
    if const.nu > 0.0:
        lam = m_b * 4.0 * const.nu * r2 * f / ((rho_a + rho_b) * (r2 + const.eta2))
        acc = acc + lam[..., None] * v_ab
    return acc


# Free-surface thresholds of particle shifting on the position divergence div r (2 inside the
# fluid in 2-D, about 1 at a flat free surface): below DIV_SURFACE a particle is on the surface
# and is not shifted; below DIV_VICINITY it is near it and is shifted only along the surface.
DIV_SURFACE = 1.5
DIV_VICINITY = 1.9


def _shifting_velocity(pairs: _Pairs, f, const: SPHConstants):
    """Particle-shifting drift [m/s]: -A h |v_a| grad C_a (Fickian shifting, Lind et al. 2012;
    the velocity-scaled coefficient of DualSPHysics, Mokos et al. 2017).

    grad C_a = sum_b (m_b / rho_b) grad_a W_ab over every neighbour (walls included, so a wall
    does not look like a free surface). Particles with div r_a = -sum_b (m_b / rho_b) r_ab .
    grad_a W_ab below ``DIV_VICINITY`` keep only the component along the surface (normal
    n = grad C / |grad C|, which points into the fluid there); below ``DIV_SURFACE`` none.
    The drift moves positions only: velocity and density are not corrected (shifts are a small
    fraction of dp per step).
    """
    vol_b = pairs.col("m") / pairs.col("rho")
    grad_c = jnp.sum((vol_b * f)[..., None] * pairs.r_ab, axis=1)  # (B, 2) [1/m]
    div_r = -jnp.sum(vol_b * pairs.r2 * f, axis=1)  # (B,) [-]
    tiny = jnp.asarray(1e-12, grad_c.dtype)
    speed = jnp.sqrt(pairs.own("u")[:, 0] ** 2 + pairs.own("w")[:, 0] ** 2 + tiny**2)
    shift = -const.shifting * const.h * speed[:, None] * grad_c
    normal = grad_c / jnp.sqrt(jnp.sum(grad_c * grad_c, axis=1, keepdims=True) + tiny)
    along = shift - jnp.sum(shift * normal, axis=1, keepdims=True) * normal
    shift = jnp.where((div_r < DIV_VICINITY)[:, None], along, shift)
    return jnp.where((div_r < DIV_SURFACE)[:, None], 0.0, shift)


def shepard_filter(position, density, idx, active, mass, is_fluid, const):
    """Shepard-filtered density of fluid particles [kg/m^3] (SPHysics, every ~30 steps).

    rho_a = sum_b m_b W_ab / sum_b (m_b / rho_b) W_ab, self-contribution included.
    """
    table, index = _table(position, active, is_fluid, mass, vol=mass / density)

    def block_sums(table, rows, idx_rows):
        pairs = _Pairs(table, index, rows, idx_rows, const.support)
        w = jnp.where(pairs.valid, const.kernel.w(pairs.r, const.h), 0.0)
        return jnp.sum(pairs.col("m") * w, axis=1), jnp.sum(pairs.col("vol") * w, axis=1)

    block = resolve_pair_block(const.pair_block, idx.shape[1])
    num, den = _blocked(block_sums, table, idx, block, const.row_devices)
    w0 = const.kernel.w(jnp.zeros((), position.dtype), const.h)
    filtered = (num + mass * w0) / (den + mass / density * w0)
    return jnp.where(jnp.asarray(is_fluid) & active, filtered, density)


def make_hydrostatic_density(const: SPHConstants):
    """Function z [m] -> hydrostatic density [kg/m^3] of the Tait fluid at elevation z, for
    the hydrostatic part of the density diffusion (Fourtakas et al. 2019).

    Only differences rho_h(z_b) - rho_h(z_a) between pair partners enter, so the profile
    continues above the still-water level z = 0 (below rho0 there): water in a crest, in
    run-up or in splash gets the same correction as below it. Fourtakas' pair form,
    rho0 ((1 + rho0 g (z_a - z_b) / B)^(1/gamma) - 1), is the same to first order in
    rho0 g dz / B (~1e-4 per smoothing length). The Tait base is kept above 1/2, which only
    binds more than 0.07 c0^2 / g above still water, far outside any flume.
    """

    def rho_h(z):
        base = 1.0 + const.rho0 * const.gravity * (-z) / const.b
        return const.rho0 * jnp.maximum(base, 0.5) ** (1.0 / const.gamma)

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
        shifting=s.shifting,
        boundary=BOUNDARY_SCHEMES[s.boundary].from_case(s),
        pair_block=AUTO_BLOCK if s.pair_block == "auto" else int(s.pair_block),
    )


AUTO_BLOCK = -1  # SPHConstants.pair_block: chosen from the list capacity when traced
_BLOCK_PAIRS = 16384  # pair slots per block on a CPU: ~16k keeps a block's data in cache


def resolve_pair_block(pair_block, capacity: int) -> int:
    """Particles per block for a list of ``capacity`` neighbours per particle.

    pair_block: ``solver.pair_block`` ("auto" or ``AUTO_BLOCK``, 0, or a size). "auto" is 0
    (one pass) off the CPU, and on a CPU the power of two nearest 16384 / capacity (256 at
    the default h = 1.6 dp, 512 at 1.3 dp), clamped to [64, 4096].
    """
    if pair_block not in ("auto", AUTO_BLOCK):
        return int(pair_block)
    if jax.default_backend() != "cpu":
        return 0
    block = 2 ** round(math.log2(_BLOCK_PAIRS / max(1, capacity)))
    return int(min(4096, max(64, block)))


def stable_time_step(const: SPHConstants, cfl: float, max_speed: float = 0.0) -> float:
    """Fixed time step [s] from the Monaghan & Kos (1999) bound at rest (physics.md).

    dt = CFL min( sqrt(h / g), h / (c0 + max_speed) ); ``max_speed`` [m/s] is an allowance for
    the flow speed in the viscous (mu) term.
    """
    dt_force = math.sqrt(const.h / const.gravity)
    dt_cv = const.h / (const.c0 + max_speed)
    return cfl * min(dt_force, dt_cv)


__all__ = [
    "AUTO_BLOCK",
    "SPHConstants",
    "compute_rates",
    "constants_from_case",
    "make_hydrostatic_density",
    "pair_acceleration",
    "pressure",
    "rate_columns",
    "resolve_pair_block",
    "shepard_filter",
    "sound_speed",
    "specific_elastic_energy",
    "stable_time_step",
]
