"""Particle layout of the 2-D flume: fluid lattice, bed, beach, end wall and paddle
(a piston, or a flap turning about its hinge).

Coordinates: x [m] from the paddle's rest position, z [m] up from the still-water level, bed at
z = -depth. Walls are dynamic boundary particles (Crespo et al. 2007) in ``boundary_layers``
staggered layers at spacing dp, whose first layer lies dp/2 behind the wall face, so that the
fluid lattice (spacing dp, first particles dp/2 in front of each face) fills the flume exactly
and a column of fluid has height ``depth``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

FLUID, WALL, PADDLE = 0, 1, 2


@dataclasses.dataclass(frozen=True, eq=False)
class Layout:
    """Static particle layout (NumPy arrays; fixes every array shape of a run).

    position: initial positions (N, 2) [m]; fluid particles first, then walls, then paddle.
    kind: particle kind (N,) in {FLUID, WALL, PADDLE}.
    mass: particle mass per unit width (N,) [kg/m]; fluid: rho_init dp^2.
    density: initial (hydrostatic) density (N,) [kg/m^3].
    graveyard: parking positions (n_fluid, 2) [m] for fluid particles that left the domain,
        far below the flume so they never interact with it.
    domain_lo, domain_hi: corners of the region [m] a fluid particle must stay inside.
    box_lo, box_size: the neighbour-search box [m] (domain and graveyard).
    normal: unit normal (N, 2) of each boundary particle's wall face, pointing into the
        fluid (zero for fluid particles).
    behind: distance (N,) [m] of each boundary particle behind its wall face (dp/2 for the
        first layer; zero for fluid particles).
    """

    position: np.ndarray
    kind: np.ndarray
    mass: np.ndarray
    density: np.ndarray
    graveyard: np.ndarray
    domain_lo: np.ndarray
    domain_hi: np.ndarray
    box_lo: np.ndarray
    box_size: np.ndarray
    dp: float
    depth: float
    normal: np.ndarray | None = None
    behind: np.ndarray | None = None

    @property
    def n_particles(self) -> int:
        return int(self.position.shape[0])

    @property
    def n_fluid(self) -> int:
        return int(np.sum(self.kind == FLUID))

    @property
    def n_boundary(self) -> int:
        return self.n_particles - self.n_fluid


def hydrostatic_density(z, rho0: float, gravity: float, b: float, gamma: float):
    """Density [kg/m^3] at elevation z [m] for p = rho0 g (-z) under the Tait equation."""
    p = rho0 * gravity * np.maximum(-np.asarray(z, float), 0.0)
    return rho0 * (1.0 + p / b) ** (1.0 / gamma)


def bed_elevation(x, depth: float, beach_start: float | None, beach_slope: float | None):
    """Elevation of the bed surface z_b(x) [m] (flat at -depth, then the beach slope)."""
    x = np.asarray(x, float)
    if beach_start is None:
        return np.full_like(x, -depth)
    return -depth + beach_slope * np.maximum(x - beach_start, 0.0)


def _layers_along(p0, p1, dp, layers, normal, stagger=True):
    """Boundary particles along the segment p0 -> p1, offset by (dp/2 + l dp) along -normal."""
    p0, p1, normal = (np.asarray(a, float) for a in (p0, p1, normal))
    length = float(np.hypot(*(p1 - p0)))
    tangent = (p1 - p0) / max(length, 1e-12)
    out = []
    for layer in range(layers):
        shift = 0.5 * dp * (layer % 2) if stagger else 0.0
        s = np.arange(shift, length + 1e-9, dp)
        base = p0 + s[:, None] * tangent - (0.5 * dp + layer * dp) * normal
        out.append(base)
    return np.concatenate(out) if out else np.zeros((0, 2))


def _drop_near(points, others, distance: float, around_x: float, reach: float):
    """``points`` without those closer than ``distance`` to any of ``others`` (where the bed
    meets the beach, the two sets of layers overlap at the toe: a point almost on top of
    another doubles the wall there). Only points within ``reach`` of x = ``around_x`` are
    compared."""
    near = np.abs(points[:, 0] - around_x) <= reach + distance
    close = others[np.abs(others[:, 0] - around_x) <= reach + 2 * distance]
    if not near.any() or len(close) == 0:
        return points
    gaps = np.hypot(*(points[near][:, None, :] - close[None, :, :]).transpose(2, 0, 1))
    drop = np.zeros(len(points), bool)
    drop[np.flatnonzero(near)] = gaps.min(axis=1) < distance - 1e-9
    return points[~drop]


def build_layout(
    case,
    *,
    max_excursion: float,
    base_height: float = 0.0,
    rho0: float,
    gravity: float,
    b: float,
    gamma: float,
    cutoff: float,
) -> Layout:
    """Particles for ``case``; ``max_excursion`` [m] is the largest |x_p - x0| any paddle
    particle reaches (a flap's, at its top).

    base_height: height above the bed [m] below which the paddle's column is a fixed wall
    (kind WALL; a flap hinged above the bed), default 0: the whole column moves.
    b: Tait coefficient B [Pa]; cutoff: neighbour search radius [m] (sizes the margins).
    """
    tank = case.tank
    length, depth, dp, layers = tank.length, tank.depth, tank.dp, tank.boundary_layers
    nz = round(depth / dp)  # a whole number: checked when the case was built (Tank)
    wall_top = tank.wall_top
    paddle_height = case.wavemaker.paddle_height or depth + wall_top
    slope, x_beach = tank.beach_slope, tank.beach_start

    # Fluid lattice, kept where it lies at least dp/2 (perpendicular) above the bed.
    if tank.fluid_length is None:
        xs = np.arange(0.5 * dp, length - 0.5 * dp + 1e-9, dp)
    else:  # a column of water (dam break): exactly fluid_length wide
        nx = round(tank.fluid_length / dp)  # a whole number (Tank)
        xs = (np.arange(nx) + 0.5) * dp
    zs = -depth + (np.arange(nz) + 0.5) * dp
    gx, gz = np.meshgrid(xs, zs, indexing="ij")
    fluid = np.stack([gx.ravel(), gz.ravel()], axis=1)
    if slope is not None:
        cos_b = 1.0 / math.sqrt(1.0 + slope**2)
        above = (fluid[:, 1] - bed_elevation(fluid[:, 0], depth, x_beach, slope)) * cos_b
        fluid = fluid[above >= 0.5 * dp - 1e-9]

    # Bed (flat part, under the paddle's whole excursion) and beach.
    x_left = -(max_excursion + (layers + 1) * dp)
    x_right = length + (layers + 0.5) * dp
    walls, faces = [], []  # faces: (a point on the face, its normal) of each group of walls
    x_flat_end = x_right if slope is None else x_beach
    walls.append(_layers_along((x_left, -depth), (x_flat_end, -depth), dp, layers, (0.0, 1.0)))
    faces.append(((x_left, -depth), (0.0, 1.0)))
    z_end = -depth
    if slope is not None:
        x_top = min(length, x_beach + (wall_top + depth) / slope)
        z_end = float(bed_elevation(x_top, depth, x_beach, slope))
        normal = np.array([-slope, 1.0]) / math.sqrt(1.0 + slope**2)
        beach = _layers_along((x_beach, -depth), (x_top, z_end), dp, layers, normal)
        walls[0] = _drop_near(walls[0], beach, 0.5 * dp, around_x=x_beach, reach=layers * dp)
        walls.append(beach)
        faces.append(((x_beach, -depth), normal))
        if x_top < length:  # beach reaches the wall top before the end wall: flat crest
            walls.append(_layers_along((x_top, z_end), (x_right, z_end), dp, layers, (0, 1)))
            faces.append(((x_top, z_end), (0.0, 1.0)))
    if z_end < wall_top:  # end wall, from the bed at x = length up to its top
        walls.append(_layers_along((length, wall_top), (length, z_end), dp, layers, (-1.0, 0.0)))
        faces.append(((length, wall_top), (-1.0, 0.0)))
    wall = np.concatenate(walls)
    # Paddle: faces +x at x = 0, from the bed to its top.
    paddle = _layers_along(
        (0.0, -depth + 0.5 * dp), (0.0, -depth + paddle_height), dp, layers, (1.0, 0.0)
    )
    fixed = paddle[:, 1] < -depth + base_height - 1e-9
    if fixed.any():  # the column under a flap's hinge: a wall at rest, facing +x
        walls.append(paddle[fixed])
        faces.append(((0.0, -depth), (1.0, 0.0)))
        paddle = paddle[~fixed]
        wall = np.concatenate(walls)
    faces.append(((0.0, -depth), (1.0, 0.0)))
    position = np.concatenate([fluid, wall, paddle])
    normal = np.concatenate(
        [np.zeros_like(fluid)]
        + [np.broadcast_to(n, g.shape) for g, (_, n) in zip([*walls, paddle], faces, strict=True)]
    )
    face_point = np.concatenate(
        [np.zeros_like(fluid)]
        + [np.broadcast_to(p, g.shape) for g, (p, _) in zip([*walls, paddle], faces, strict=True)]
    )
    behind = np.sum((face_point - position) * normal, axis=1)
    kind = np.concatenate(
        [np.full(len(fluid), FLUID), np.full(len(wall), WALL), np.full(len(paddle), PADDLE)]
    ).astype(np.int8)
    density = hydrostatic_density(position[:, 1], rho0, gravity, b, gamma)
    mass = np.where(kind == FLUID, density * dp**2, rho0 * dp**2)

    # The domain reaches one depth above the highest wall: splash that rises over the walls
    # stays in the flow up to there before it counts as escaped.
    top = max(wall_top, paddle_height - depth) + depth + 2 * cutoff
    domain_lo = np.array([x_left - 2 * dp, -depth - (layers + 2) * dp])
    domain_hi = np.array([x_right + 2 * dp, top])
    # Graveyard: the initial fluid lattice shifted below the domain, a few cut-offs apart.
    drop = (domain_hi[1] - domain_lo[1]) + (fluid[:, 1].max() - fluid[:, 1].min()) + 4 * cutoff
    graveyard = fluid - np.array([0.0, drop])
    box_lo = np.array([domain_lo[0] - 2 * cutoff, graveyard[:, 1].min() - 2 * cutoff])
    box_hi = domain_hi + 2 * cutoff
    return Layout(
        position=position,
        kind=kind,
        mass=mass,
        density=density,
        graveyard=graveyard,
        domain_lo=domain_lo,
        domain_hi=domain_hi,
        box_lo=box_lo,
        box_size=box_hi - box_lo,
        dp=dp,
        depth=depth,
        normal=normal.astype(float),
        behind=behind,
    )
