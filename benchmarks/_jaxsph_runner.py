"""JAX-SPH (PyPI ``jax-sph`` 0.1.0) side of ``benchmarks/vs_jaxsph.py``; runs in JAX-SPH's venv.

Reads the particle geometry that ``vs_jaxsph.py`` wrote (``--geometry`` .npz: positions and
tags of the sphjax still-tank layout), builds the same still tank with JAX-SPH's own Python API
and times its forward step; writes one JSON object to ``--out`` (and prints it last on stdout).

How the case is built (JAX-SPH 0.1.0 API, as ``jax_sph/simulate.py`` does it):

* config: ``jax_sph.defaults.set_defaults()`` with case.dim = 2, case.dx = dp, SI units
  (rho_ref = rho0, g_ext_magnitude = g, u_ref = sqrt(g depth), c_ref_factor = 10 so that
  c_ref = 10 sqrt(g depth) = sphjax's c0), eos Tait with gamma = 7 and no background pressure
  (free surface), solver "SPH" (standard WCSPH, tvf = 0), density_evolution = True (continuity
  equation, as sphjax), is_bc_trick = True (Adami et al. 2012 generalised wall BC, as in
  JAX-SPH's dam-break case), artificial_alpha as given, kernel "WC2K" (Wendland C2, which
  JAX-SPH's WCSPH builds with h = 1.3 dx, support 2h = 2.6 dx).
* case: ``HydrostaticTank``, a ``jax_sph.case_setup.SimulationSetup`` subclass (the case files
  of JAX-SPH's repository are not in the wheel) whose positions/tags are the given ones shifted
  into JAX-SPH's periodic box (box = particle extent + a margin of several cut-offs on every
  side, so nothing interacts across the periodic boundary), zero initial velocity, gravity
  -g in z, and JAX-SPH's usual no-slip wall treatment in ``_boundary_conditions_fn``;
  ``case.initialize()`` then gives dt (its CFL rule), the EoS and the state dict. The fluid
  density is then set hydrostatic (JAX-SPH starts at rho_ref), like sphjax's.
* solver: ``jax_sph.solver.WCSPH(...).forward_wrapper()``; integrator
  ``jax_sph.integrator.si_euler`` (semi-implicit Euler: ONE rate evaluation and one
  neighbour-list update per step); neighbour list ``jax_sph.partition.neighbor_list`` with
  the arguments of simulate.py (backend jaxmd_vmap, Sparse format, mask_self = False,
  capacity_multiplier = 1.25) and dr_threshold (Verlet skin) as given (simulate.py uses 0:
  rebuilt whenever any particle moved).

Timing: ``jax.jit(lax.scan(advance, ..., length=steps))`` compiled ahead of time (compile time
reported separately), a warm-up call (a separately compiled ``warmup_steps``-step scan), then
timed calls continuing the run: ``repeats`` of them, or with ``--serve`` one per request of the
parent (which interleaves them with sphjax's, so both see the same machine load);
optionally also JAX-SPH's own driver style (a Python loop over ``jit(advance)`` with the
per-step overflow check of simulate.py).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import sys
import time


def build(args):
    import jax.numpy as jnp
    import numpy as np
    from jax_sph import partition
    from jax_sph.case_setup import SimulationSetup
    from jax_sph.defaults import set_defaults
    from jax_sph.integrator import si_euler
    from jax_sph.jax_md.partition import Sparse
    from jax_sph.solver import WCSPH
    from jax_sph.utils import Tag
    from omegaconf import OmegaConf

    geo = np.load(args.geometry)
    r = np.asarray(geo["position"], np.float64)
    tag = np.where(np.asarray(geo["is_fluid"]), int(Tag.FLUID), int(Tag.SOLID_WALL))
    dp, depth, rho0, g = (float(geo[k]) for k in ("dp", "depth", "rho0", "gravity"))
    gamma, z_surface = float(geo["gamma"]), float(geo["z_surface"])

    cfg = set_defaults(OmegaConf.create({}))
    cfg.config = "hydrostatic_tank.yaml"  # only its base name is used (case name)
    cfg.case.source = "hydrostatic_tank.py"
    cfg.case.dim = 2
    cfg.case.dx = dp
    cfg.case.rho_ref = rho0
    cfg.case.g_ext_magnitude = g
    cfg.case.u_ref = math.sqrt(g * depth)
    cfg.case.c_ref_factor = 10.0
    cfg.case.viscosity = args.viscosity
    cfg.dtype = "float32"
    cfg.solver.name = "SPH"
    cfg.solver.tvf = 0.0
    cfg.solver.density_evolution = True
    cfg.solver.is_bc_trick = True
    cfg.solver.artificial_alpha = args.alpha
    cfg.solver.t_end = 1.0
    cfg.kernel.name = args.kernel
    cfg.eos.gamma = gamma
    cfg.eos.p_bg_factor = 0.0
    cfg.nl.backend = "jaxmd_vmap"

    cutoff_guess = 3.0 * dp * 1.3
    margin = 4.0 * cutoff_guess + 2.0 * depth
    lo = r.min(axis=0) - margin
    r_box = r - lo
    box = r.max(axis=0) - lo + margin

    class HydrostaticTank(SimulationSetup):
        """Still water in an open tank; particles given (the sphjax layout)."""

        def _box_size2D(self, n_walls):
            return np.asarray(box)

        def _box_size3D(self, n_walls):
            raise NotImplementedError("2-D case")

        def _init_pos2D(self, box_size, dx, n_walls):
            return jnp.asarray(r_box, jnp.float32), jnp.asarray(tag)

        def _init_walls_2d(self):
            raise NotImplementedError("wall normals are not used (no free slip, no RIE)")

        def _init_walls_3d(self):
            raise NotImplementedError("2-D case")

        def _init_velocity2D(self, r):
            return jnp.zeros_like(r)

        def _init_velocity3D(self, r):
            return jnp.zeros_like(r)

        def _external_acceleration_fn(self, r):
            return jnp.zeros_like(r).at[:, 1].set(-self.case.g_ext_magnitude)

        def _boundary_conditions_fn(self, state):
            wall = state["tag"] == Tag.SOLID_WALL
            for key in ("u", "v", "dudt", "dvdt"):
                state[key] = jnp.where(wall[:, None], 0.0, state[key])
            state["p"] = jnp.where(wall, 0.0, state["p"])
            return state

    with contextlib.redirect_stdout(sys.stderr):  # initialize() prints; keep stdout for JSON
        case = HydrostaticTank(cfg)
        (cfg, box_size, state, g_ext_fn, bc_fn, nw_fn, eos, _key, disp_fn, shift_fn) = (
            case.initialize()
        )
    # Hydrostatic start (sphjax starts hydrostatic; JAX-SPH's initialize gives rho_ref).
    z = np.asarray(r[:, 1])
    p_h = rho0 * g * np.maximum(z_surface - z, 0.0)
    rho_h = eos.rho_fn(jnp.asarray(p_h, jnp.float32))
    fluid = state["tag"] == Tag.FLUID
    state["rho"] = jnp.where(fluid, rho_h, state["rho"]).astype(jnp.float32)
    state["p"] = eos.p_fn(state["rho"])
    state["mass"] = jnp.where(fluid, state["rho"] * dp**2, state["mass"]).astype(jnp.float32)

    solver = WCSPH(
        disp_fn,
        eos,
        g_ext_fn,
        cfg.case.dx,
        cfg.case.dim,
        cfg.solver.dt,
        cfg.case.c_ref,
        cfg.solver.eta_limiter,
        cfg.solver.name,
        cfg.kernel.name,
        cfg.solver.is_bc_trick,
        cfg.solver.density_evolution,
        cfg.solver.artificial_alpha,
        cfg.solver.free_slip,
        cfg.solver.density_renormalize,
        cfg.solver.heat_conduction,
    )
    forward = solver.forward_wrapper()
    kernel = solver._kernel_fn
    skin = args.skin_over_h * (1.0 / kernel._one_over_h)
    neighbor_fn = partition.neighbor_list(
        disp_fn,
        box_size,
        r_cutoff=kernel.cutoff,
        backend=cfg.nl.backend,
        dr_threshold=skin,
        capacity_multiplier=1.25,
        mask_self=False,
        format=Sparse,
        num_particles_max=state["r"].shape[0],
        num_partitions=cfg.nl.num_partitions,
        pbc=np.array(cfg.case.pbc),
    )
    num_particles = (state["tag"] != Tag.PAD_VALUE).sum()
    neighbors = neighbor_fn.allocate(state["r"], num_particles=num_particles)
    advance = si_euler(cfg.solver.tvf, forward, shift_fn, bc_fn, nw_fn)
    info = {
        "kernel": args.kernel,
        "kernel_class": type(kernel).__name__,
        "h": 1.0 / float(kernel._one_over_h),
        "h_over_dp": (1.0 / float(kernel._one_over_h)) / dp,
        "support": float(kernel.cutoff),
        "support_over_dp": float(kernel.cutoff) / dp,
        "skin": skin,
        "skin_over_h": args.skin_over_h,
        "dt": float(cfg.solver.dt),
        "c0": float(cfg.case.c_ref),
        "box_size": [float(b) for b in np.asarray(box_size)],
    }
    return cfg, state, neighbors, neighbor_fn, advance, num_particles, info


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--geometry", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--steps", type=int, default=200)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--warmup-steps", type=int, default=20)
    p.add_argument(
        "--loop-steps",
        type=int,
        default=0,
        help="also time JAX-SPH's Python step loop over this many steps (0 = off)",
    )
    p.add_argument("--kernel", default="WC2K")
    p.add_argument("--skin-over-h", type=float, default=0.0)
    p.add_argument("--alpha", type=float, default=0.01)
    p.add_argument("--viscosity", type=float, default=1e-3)
    p.add_argument(
        "--serve",
        action="store_true",
        help="after compiling and warming up, print '@@ {\"ready\": ...}' and make one timed "
        "call per 'time' line read on stdin (answering '@@ {\"t\": seconds}') until 'done'; "
        "lets the parent interleave its own timed calls with these",
    )
    args = p.parse_args(argv)

    import jax
    import numpy as np

    if jax.config.read("jax_enable_x64"):
        raise SystemExit("x64 must be off: the benchmark is float32")
    t0 = time.perf_counter()
    cfg, state, nbrs, neighbor_fn, advance, num_particles, info = build(args)
    setup_s = time.perf_counter() - t0
    n = int(state["r"].shape[0])
    dt = float(cfg.solver.dt)
    steps = args.steps

    def scan_of(length):
        def run_k(st, nb):
            def body(carry, _):
                s, b = carry
                s, b = advance(dt, s, b)
                return (s, b), None

            (st, nb), _ = jax.lax.scan(body, (st, nb), None, length=length)
            return st, nb

        return jax.jit(run_k)

    t0 = time.perf_counter()
    compiled = {"main": scan_of(steps).lower(state, nbrs).compile()}
    compile_s = time.perf_counter() - t0
    compiled["warm"] = scan_of(args.warmup_steps).lower(state, nbrs).compile()
    reallocations = 0

    def call(st, nb, which):
        nonlocal reallocations
        for _ in range(4):
            t = time.perf_counter()
            st2, nb2 = compiled[which](st, nb)
            jax.block_until_ready((st2, nb2))
            t = time.perf_counter() - t
            if not bool(nb2.did_buffer_overflow):
                return st2, nb2, t
            reallocations += 1  # redo on a bigger list (shapes change: recompile, untimed)
            nb = neighbor_fn.allocate(st["r"], num_particles=num_particles)
            length = steps if which == "main" else args.warmup_steps
            compiled[which] = scan_of(length).lower(st, nb).compile()
        raise RuntimeError("neighbour list keeps overflowing")

    state, nbrs, warm_s = call(state, nbrs, "warm")
    times = []

    def timed():
        nonlocal state, nbrs
        ref = np.asarray(nbrs.reference_position)
        state, nbrs, t = call(state, nbrs, "main")
        times.append(t)
        return t, not np.array_equal(ref, np.asarray(nbrs.reference_position))

    rebuilt = None
    if args.serve:  # one timed call per "time" line on stdin, until "done"
        _emit({"ready": True, "compile_s": compile_s, "warmup_s": warm_s})
        for line in sys.stdin:
            if line.strip() == "done":
                break
            t, rebuilt = timed()
            _emit({"t": t})
    else:
        for _ in range(args.repeats):
            _, rebuilt = timed()
    if not times:
        raise SystemExit("no timed call was made")

    rho = np.asarray(state["rho"])
    fluid = np.asarray(state["tag"]) == 0
    finite = bool(np.all(np.isfinite(np.asarray(state["r"]))) and np.all(np.isfinite(rho)))
    idx = np.asarray(nbrs.idx)
    valid = idx[0] < n
    edges = int(valid.sum())
    r = np.asarray(state["r"])
    d = np.linalg.norm(r[idx[0][valid]] - r[idx[1][valid]], axis=1)
    in_support = (d < info["support"]) & (idx[0][valid] != idx[1][valid])

    out = {
        "code": "jax-sph",
        "jax_sph_version": _version("jax-sph"),
        "jax_version": jax.__version__,
        "jaxlib_version": _version("jaxlib"),
        "device": str(jax.devices()[0]),
        "device_kind": jax.devices()[0].device_kind,
        "platform": jax.devices()[0].platform,
        "dtype": str(state["r"].dtype),
        "n_particles": n,
        "n_fluid": int(fluid.sum()),
        "steps": steps,
        "repeats": len(times),
        "scanned": True,
        "loop": "jax.lax.scan over jax_sph.integrator.si_euler advance (one jitted call)",
        "integrator": "jax_sph.integrator.si_euler (semi-implicit Euler)",
        "rate_evaluations_per_step": 1,
        "neighbor_updates_per_step": 1,
        "neighbor_list": "jax_sph.partition.neighbor_list(backend='jaxmd_vmap', format=Sparse, "
        "mask_self=False, capacity_multiplier=1.25)",
        "neighbor_list_edges_capacity": int(idx.shape[1]),
        "neighbor_list_edges_used": edges,
        "neighbor_list_entries_per_particle": edges / n,
        "neighbors_in_support_per_particle_final": float(in_support.sum()) / n,
        "neighbor_reallocations": reallocations,
        "neighbor_list_rebuilt_in_last_call": rebuilt,
        "setup_s": setup_s,
        "compile_s": compile_s,
        "warmup_steps": args.warmup_steps,
        "warmup_s": warm_s,
        "times_s": times,
        "best_s": min(times),
        "median_s": float(np.median(times)),
        "particle_steps_per_s": n * steps / min(times),
        "particle_steps_per_s_median": n * steps / float(np.median(times)),
        "finite": finite,
        "max_density_deviation_fluid": float(np.max(np.abs(rho[fluid] / cfg.case.rho_ref - 1))),
        **info,
    }

    if args.loop_steps > 0:  # JAX-SPH's own driver style (simulate.py), for reference
        adv = jax.jit(advance)
        s_, n_ = adv(dt, state, nbrs)
        jax.block_until_ready(s_)
        t0 = time.perf_counter()
        for _ in range(args.loop_steps):
            s_, n_new = adv(dt, s_, n_)
            if n_new.did_buffer_overflow:
                n_ = neighbor_fn.allocate(s_["r"], num_particles=num_particles)
            else:
                n_ = n_new
        jax.block_until_ready(s_)
        t = time.perf_counter() - t0
        out["python_loop_steps"] = args.loop_steps
        out["python_loop_particle_steps_per_s"] = n * args.loop_steps / t

    text = json.dumps(out, indent=2)
    with open(args.out, "w") as f:
        f.write(text)
    if args.serve:
        _emit({"done": True})
    else:
        print(text)
    return 0


def _emit(message: dict) -> None:
    """One protocol line for the parent process (``@@ `` + JSON) on stdout."""
    sys.stdout.write("@@ " + json.dumps(message) + "\n")
    sys.stdout.flush()


def _version(dist: str) -> str | None:
    try:
        from importlib.metadata import version

        return version(dist)
    except Exception:
        return None


if __name__ == "__main__":
    sys.exit(main())
