"""A hand-built reverse-mode rule for the SPH rates that needs no scatter-add.

``compute_rates`` is a sum over the pairs of a dense neighbour list. JAX's own reverse mode
transposes the neighbour gather ``table[idx]`` into a scatter-add, and it stores (or, under
``jax.checkpoint``, recomputes) every pair term. Here the backward pass uses instead the
structure of the pair sums: every output of particle a is a sum over its neighbours b of a
pair term ``t(a, b)``, and the neighbour list is symmetric (b is a neighbour of a exactly when
a is one of b, the support and the masks being symmetric). Given the output cotangents, the
cotangent-weighted sum of every pair term is therefore a sum over unordered pairs of

    G(a, b) = <ct_a, t(a, b)> + <ct_b, t(b, a)>,

and the cotangent of particle a's inputs is the sum over its own neighbours of dG(a, b)/da,
with b's data held fixed. Each row reads its neighbours' data and cotangents with a gather
(as the forward pass does) and JAX differentiates the elementwise ``G`` with respect to the
row's own data only, so no scatter is needed and nothing per pair is stored: the residuals of
the rule are the rates' inputs.

``G`` is written out for each term of ``sphjax._physics._pair_rates`` (continuity, density
diffusion with its hydrostatic correction, pressure, artificial and laminar viscosity, XSPH);
particle shifting is not pair-separable (a nonlinear function of per-particle sums), so a
case with shifting needs JAX's own rule (``rates_function`` says so; ``calibrate`` asks
``covers`` and picks it).
``tests/test_adjoint.py`` checks the rule against JAX's in float64. The symmetry it relies on
holds for every list that did not overflow, and an overflow is an error of its own.

Cost at 21k particles on 2 CPU cores: the cotangents of one rate evaluation take about 2.5x
the evaluation itself, against about 3.7x by JAX's rule; reverse mode through a rollout is about
1.7x faster (README, Performance). A closed form of dG/da written out by hand was no faster
than JAX's derivative of ``G``, so the code keeps the latter.

A ``jax.custom_vjp`` rule cannot be used in forward mode (``jax.jvp``): ``make_rollout``
chooses it only with ``adjoint="pair_symmetric"``.
"""

from __future__ import annotations

from functools import partial

import jax
import jax.numpy as jnp
from jax.ad_checkpoint import checkpoint_name

from ._physics import (
    SPHConstants,
    _blocked,
    _Pairs,
    _table,
    compute_rates,
    pressure,
    rate_columns,
    resolve_pair_block,
    sound_speed,
)

ADJOINTS = ("autodiff", "pair_symmetric")
# The checkpoint name of the rates an evaluation returns and of the inputs the rule keeps:
# a rematerialised step that saves these (``sphjax._rollout``) skips the pair sums when it is
# recomputed in the backward pass.
RATES_NAME = "sph_rates"


def covers(const: SPHConstants) -> bool:
    """Whether the pair-symmetric rule covers every term ``const`` switches on (all but
    particle shifting, which is not a sum of pair terms)."""
    return const.shifting == 0.0


def rates_function(adjoint: str, const: SPHConstants):
    """The rates function for ``adjoint``: "autodiff" (``compute_rates``, JAX's own rules:
    forward and reverse mode) or "pair_symmetric" (``pair_symmetric_rates``: reverse mode
    only, and faster). A bad name, or a term the rule does not cover, is an error."""
    if adjoint not in ADJOINTS:
        raise ValueError(f"adjoint = {adjoint!r}: must be one of {', '.join(map(repr, ADJOINTS))}")
    if adjoint == "autodiff":
        return compute_rates
    if not covers(const):
        raise ValueError(
            f"adjoint = 'pair_symmetric' does not cover solver.shifting = {const.shifting} "
            "(particle shifting is not a sum of pair terms); use adjoint = 'autodiff', or "
            "solver.shifting = 0"
        )
    return pair_symmetric_rates


def _pair_objective(own, pairs: _Pairs, const: SPHConstants, hydro_z):
    """Sum over the block's pairs of G(a, b) as a function of the rows' own data.

    own: dict of (B, 1) arrays x, z, u, w, rho (the differentiated row data); the neighbour
    data, the masses, the masks and every cotangent come from ``pairs`` (held fixed).
    """
    valid = pairs.valid
    r_ab = jnp.stack([own["x"] - pairs.col("x"), own["z"] - pairs.col("z")], -1)
    r2 = jnp.where(valid, jnp.sum(r_ab * r_ab, axis=-1), const.support**2)
    r = jnp.sqrt(r2)
    f = jnp.where(valid, const.kernel.grad_factor(r, const.h), 0.0)
    v_ab = jnp.stack([own["u"] - pairs.col("u"), own["w"] - pairs.col("w")], -1)
    vr = jnp.sum(v_ab * r_ab, axis=-1)
    m_a, m_b = pairs.own("m"), pairs.col("m")
    rho_a, rho_b = own["rho"], pairs.col("rho")
    # Cotangents: of acceleration (only moving particles have one), density rate, drift.
    lam_a = jnp.stack([pairs.own("ct_ax"), pairs.own("ct_az")], -1)
    lam_b = jnp.stack([pairs.col("ct_ax"), pairs.col("ct_az")], -1)
    mu_a, mu_b = pairs.own("ct_rho"), pairs.col("ct_rho")
    # sum_b <lam_a, m_b s r_ab> + <lam_b, m_a s r_ba> = <m_b lam_a - m_a lam_b, r_ab> s.
    lam_r = jnp.sum((m_b[..., None] * lam_a - m_a[..., None] * lam_b) * r_ab, axis=-1)

    # Continuity: t(a, b) = m_b vr f, symmetric in vr and f.
    g = vr * f * (mu_a * m_b + mu_b * m_a)
    if const.delta > 0.0:
        fluid_pair = pairs.own_fluid & pairs.nb_fluid
        s_a, s_b = rho_a, rho_b
        if hydro_z is not None:
            s_a, s_b = s_a - hydro_z(own["z"]), s_b - pairs.col("rho_h")
        q = jnp.where(fluid_pair, 2.0 * r2 * f / (r2 + const.eta2), 0.0)  # psi = q (s_a - s_b)
        coupling = mu_a * m_b / rho_b - mu_b * m_a / rho_a
        g = g + const.delta * const.h * const.c0 * q * (s_a - s_b) * coupling
    coef = pressure(rho_a, const) / rho_a**2 + pressure(rho_b, const) / rho_b**2
    if const.alpha > 0.0:
        c_ab = 0.5 * (sound_speed(rho_a, const) + sound_speed(rho_b, const))
        mu = const.h * vr / (r2 + const.eta2)
        coef = coef + jnp.where(vr < 0.0, -const.alpha * c_ab * mu / (0.5 * (rho_a + rho_b)), 0.0)
    g = g - coef * f * lam_r
    if const.nu > 0.0:
        lam_s = 4.0 * const.nu * r2 * f / ((rho_a + rho_b) * (r2 + const.eta2))
        lam_v = jnp.sum((m_b[..., None] * lam_a - m_a[..., None] * lam_b) * v_ab, axis=-1)
        g = g + lam_s * lam_v
    if const.xsph > 0.0:
        fluid_pair = pairs.own_fluid & pairs.nb_fluid
        w = jnp.where(valid & fluid_pair, const.kernel.w(r, const.h), 0.0)
        xi_a = jnp.stack([pairs.own("ct_dx"), pairs.own("ct_dz")], -1)
        xi_b = jnp.stack([pairs.col("ct_dx"), pairs.col("ct_dz")], -1)
        xi_v = jnp.sum((m_b[..., None] * xi_a - m_a[..., None] * xi_b) * v_ab, axis=-1)
        g = g - const.xsph * w / (0.5 * (rho_a + rho_b)) * xi_v
    return jnp.sum(g)


@partial(jax.custom_vjp, nondiff_argnums=(6, 7, 8))
def pair_symmetric_rates(position, velocity, density, idx, active, mass, is_fluid, const, hydro_z):
    """``compute_rates`` (same arguments, same values) with the pair-symmetric reverse rule.

    Reverse mode gives cotangents for position, velocity and density; idx, active and mass
    get none (they are integer, boolean and fixed by the layout).
    """
    return compute_rates(position, velocity, density, idx, active, mass, is_fluid, const, hydro_z)


def _fwd(position, velocity, density, idx, active, mass, is_fluid, const, hydro_z):
    out = compute_rates(position, velocity, density, idx, active, mass, is_fluid, const, hydro_z)
    kept = checkpoint_name((position, velocity, density), RATES_NAME)
    return out, (*kept, idx, active, mass)


def _bwd(is_fluid, const, hydro_z, residuals, cotangents):
    position, velocity, density, idx, active, mass = residuals
    ct_acc, ct_rho, ct_drift = cotangents
    moving = (jnp.asarray(is_fluid) & active)[:, None]
    ct_acc = jnp.where(moving, ct_acc, 0.0).astype(position.dtype)
    # The forward pass's columns, and the cotangents beside them.
    fields = rate_columns(position, velocity, density, const, hydro_z)
    if "rho_h" not in fields:
        hydro_z = None
    fields |= {
        "ct_ax": ct_acc[:, 0],
        "ct_az": ct_acc[:, 1],
        "ct_rho": ct_rho.astype(position.dtype),
    }
    if const.xsph > 0.0:
        ct_drift = jnp.where(moving, ct_drift, 0.0).astype(position.dtype)
        fields["ct_dx"], fields["ct_dz"] = ct_drift[:, 0], ct_drift[:, 1]
    table, index = _table(position, active, is_fluid, mass, **fields)

    def block_cotangents(table, rows, idx_rows):
        pairs = _Pairs(table, index, rows, idx_rows, const.support)
        own = {k: pairs.own(k) for k in ("x", "z", "u", "w", "rho")}
        grads = jax.grad(_pair_objective)(own, pairs, const, hydro_z)
        return tuple(grads[k][:, 0] for k in ("x", "z", "u", "w", "rho"))

    block = resolve_pair_block(const.pair_block, idx.shape[1])
    gx, gz, gu, gw, grho = _blocked(block_cotangents, table, idx, block, const.row_devices)
    ct_position = jnp.stack([gx, gz], -1).astype(position.dtype)
    ct_velocity = jnp.stack([gu, gw], -1).astype(velocity.dtype)
    return ct_position, ct_velocity, grho.astype(density.dtype), None, None, None


pair_symmetric_rates.defvjp(_fwd, _bwd)


__all__ = ["ADJOINTS", "RATES_NAME", "covers", "pair_symmetric_rates", "rates_function"]
