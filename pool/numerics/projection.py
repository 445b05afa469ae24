"""MPS incompressible free-surface flow step (paper §2.1, Eq. 1 and Eq. 7), composable.

API for the other pool modules (surface tension, Marangoni, wettability, thermal, the
weld-pool step)
-----------------------------------------------------------------------------------
The runs drive the step through the one time loop (:func:`pool.run.loop.run_loop`; the flow
validation cases through :func:`pool.run.flow.run_flow`); one step of it is::

    from pool.numerics.guards import FlowDivergence
    from pool.numerics.projection import FlowParams, FlowWorkspace, flow_step
    from pool.numerics.timestep import stable_dt

    params = FlowParams(l0=1.5e-4, rho=7000.0, gravity=(0.0, -9.81), dt_max=5e-6,
                        domain=(xmin, xmax, ymin, ymax))
    ws = FlowWorkspace(params)                 # neighbour cache, diagnostics, timers
    while t < t_end:
        ws.update_neighbors(state.pos)         # optional: refresh the list for your kernels
        a_surf = ...                           # (N, 2) m s-2: surface tension + Marangoni +
                                               #   wettability + arc shear, at state.pos
        p_arc = ...                            # (N,) Pa: Dirichlet pressure of surface
                                               #   particles (arc pressure), or None (0)
        dt = min(stable_dt(state.vel, state.kind, params.l0, params.dt_max,
                           extra_accel=a_surf, gravity=params.gravity), thermal_dt)
        info = flow_step(state, params, dt, ws, nu=nu_of_T, extra_accel=a_surf,
                         surface_pressure=p_arc)
        t += dt

* ``state`` is a :class:`pool.numerics.particles.Particles`; ``flow_step`` replaces ``state.pos``,
  ``state.vel`` and ``state.pressure`` by new arrays **only if the step passed the
  divergence guard**; otherwise it raises :class:`pool.numerics.guards.FlowDivergence` (step,
  particle, kind, quantity, value, ``last_good`` = copy of the unchanged state).
* Only ``kind == FLUID`` particles move. SOLID particles (same material, not yet molten)
  act as walls: immobile, velocity set to 0, in the pressure solve, no-slip for viscosity.
  WALL particles are immobile, keep their stored velocity (0: no-slip wall), are in the
  PPE. DUMMY particles only complete the number density. Changing ``state.kind`` between
  steps (melting/solidification) is allowed; nothing is cached per kind.
* ``nu``: kinematic viscosity [m² s-1], scalar or (N,) array (temperature dependent, the
  caller evaluates ν(T)); pair value = harmonic mean (:mod:`pool.numerics.viscosity`).
* ``extra_accel``: (N, 2) float64 [m s-2] explicit acceleration added with gravity before
  the viscous and pressure stages (paper: "gravity and surface tension terms are calculated
  by an explicit method"); rows of non-fluid particles are ignored. Arc shear (Eq. 25) can
  be given as Δu/Δt here.
* ``surface_pressure``: (N,) float64 [Pa], the Dirichlet value taken by particles detected
  as free surface (gauge; None = 0 everywhere).
* After a step, ``ws.number_density`` and ``ws.surface`` hold n* (re_n, dimensionless) and
  the free-surface flags (int8) at the temporary positions of that step;
  ``ws.indptr``/``ws.indices`` is a CSR neighbour list valid for ``state.pos`` and every
  radius up to ``params.re_lap`` (built with ``re_lap + skin``; call
  ``ws.update_neighbors(state.pos)`` to refresh it before using it for your own kernels).

Algorithm of one step (Koshizuka & Oka 1996; paper §2.1), Δt given:

1. u* = u + Δt (g + a_extra)                           explicit terms (FLUID only)
2. u** from (I − Δt ν∇²) u** = u*   (implicit; explicit u** = u* + Δt ν∇²u if
   ``viscosity="explicit"`` or the diffusion number ν_max Δt/l0² < visc_implicit_min)
3. r* = r + Δt u**; collision guard at r* (pool.numerics.collision), r* += Δt Δu_col
4. n*, free surface at r* (pool.numerics.free_surface; none if ``free_surface=False``)
5. PPE with the Tanaka–Masunaga mixed source (velocity divergence of ``divergence``;
   density-term weight γ, scaled by the step's Courant number if ``gamma_scaling=
   "courant"``) and quasi-compressibility, CSR in numba,
   CG preconditioned with modified D-ILU by Eisenstat's trick (default), relaxed MILU(0),
   MILU(0) of a row-sum-lumped sparser copy, or Jacobi, warm-started from the previous
   pressure, ||b − A p|| ≤ ppe_rtol ||b|| (default 1e-6)
   (pool.numerics.ppe); negative pressures clamped to 0 (Koshizuka's code; optional)
6. u^{k+1} = u** − (Δt/ρ)⟨∇P⟩, r^{k+1} = r* − (Δt²/ρ)⟨∇P⟩ (minimum-pressure gradient
   with the Khayyer–Gotoh correction matrix by default; ``gradient="min"`` is plain
   Koshizuka–Oka, ``"symmetric"`` the momentum-conserving pair form)
7. divergence guard (pool.numerics.guards), commit.

``ws.step`` counts committed steps (it names the step in a FlowDivergence);
``ws.timers`` accumulates wall seconds in neighbours / PPE assembly / PPE solve / rest.

Choices (docs/model.md, section 3): the collision distance is 0.9 l0 (``col_dist_factor``;
Koshizuka's sample code uses 0.5 l0, with which the surface layer of a tank at rest sinks
into the one below; N3); the minimum-pressure gradient carries the Khayyer–Gotoh correction
matrix (N2); the hexagonal lattice (``lattice="hexagonal"``) is the packing in which a tank
stays at rest, while the square lattice re-forms into hexagonal domains (N8).

Effective radii: ``re_n = 2.1 l0`` for number density, gradient, divergence and surface
detection; ``re_lap = 3.1 l0`` for the Laplacian (PPE, viscosity) — the textbook values of
benchmarks.md. ``re_n_factor=2.4`` lowers the dam-break front error but breaks the
surface-tension drop, whose potential constants are derived for 2.1 l0 (N6).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numba as nb
import numpy as np

from .collision import collision_velocity_change, collision_velocity_change_parallel
from .free_surface import detect_free_surface
from .gradient import (pressure_gradient_corrected_w, pressure_gradient_corrected_w_parallel,
                       pressure_gradient_min, pressure_gradient_symmetric)
from .guards import check_flow_state, raise_if_bad
from .linear_solvers import (milu0, pcg_jacobi, pcg_mdilu, pcg_mdilu_split, pcg_milu_sparse,
                             pcg_preconditioned)
from .mps import (LATTICES, filtered_density_divergence, lattice_constants, vector_divergence,
                  vector_divergence_corrected)
from .neighbors import (_max_displacement, _neighbor_list_and_order,
                        _neighbor_list_and_order_parallel)
from .particles import DUMMY, FLUID, SOLID, Particles
from .ppe import assemble_ppe, assemble_ppe_split, gather_unknowns, ppe_source, scatter_pressure
from .viscosity import implicit_viscosity, viscous_acceleration, viscous_acceleration_parallel


# particle count from which the gather kernels (neighbour search, explicit viscosity,
# collision, pressure gradient) run over numba's threads when there are several (their
# threaded twins give bitwise the serial results); below it a thread launch costs more
# than it saves
PARALLEL_MIN_PARTICLES = 10000


def use_threads(n: int) -> bool:
    """Whether the flow step of ``n`` particles uses the threaded kernels."""
    return n >= PARALLEL_MIN_PARTICLES and nb.get_num_threads() > 1


@dataclass
class FlowParams:
    """Parameters of the flow step (SI units). Derived lattice constants are filled in.

    l0: particle spacing [m]; rho: density [kg m-3]; gravity [m s-2];
    re_n_factor, re_lap_factor: effective radii / l0; beta, beta_low, f_min: free-surface
    thresholds (pool.numerics.free_surface); gamma: weight of the number-density source (Tanaka &
    Masunaga 2010); div_weight: weight of the divergence source (1; 0 with gamma = 1 is
    Eq. 7 as printed); compressibility α [Pa-1]; ppe_rtol, ppe_maxiter: PCG stop;
    ppe_preconditioner: "mdilu" (default: modified D-ILU, omega = mdilu_omega, applied
    with Eisenstat's trick, :func:`pool.numerics.linear_solvers.pcg_mdilu`: no factorisation, one
    forward and one backward substitution per iteration; measured on PPE systems of the
    5 mm / 2.5 mm dam break (CPU time of one solve to the same rtol): 5.1 / 29 ms against
    5.9 + 4.5 / 39 + 16 ms (solve + factorisation, refactorised on ~30 % of the steps) for
    "milu": more iterations (33 / 44 against 21 / 31) at about 60 % of the cost each; in
    instructions (callgrind, 5 mm): 117e6 per solve against 122e6 + 46e6),
    "milu_sparse" (relaxed MILU(0),
    omega = milu_omega, of the PPE matrix with off-diagonals below milu_drop × the row maximum lumped onto the diagonal;
    ~20 % faster than "milu" on the 5 mm dam break but 6x more iterations on the tank at
    rest, so not the default), "milu" (MILU(0) of the full matrix; the factors are
    reused for up to milu_reuse_steps steps while the set and numbering of the unknowns is
    unchanged — an older factorisation is still an SPD preconditioner) or "jacobi";
    wall_surface: 1 = WALL particles may be Dirichlet free surface (density criterion);
    surface_detector: free-surface method, "asymmetry" (default) or "sector";
    det_min: corrected-gradient fallback threshold;
    viscosity: "implicit" or "explicit"; visc_rtol; visc_implicit_min: below this
    diffusion number ν_max Δt / l0² the implicit step is replaced by the explicit update
    (they agree to O(d²), and the explicit one is stable there), saving a matrix build; gradient: "min" (Koshizuka & Oka) or
    "symmetric" (momentum-conserving); clamp_negative_pressure; col_dist_factor: collision
    distance / l0 (0.9, see the module docstring), restitution; skin_factor: Verlet skin / l0 of the cached neighbour list; dt_max [s]
    ceiling; courant; domain (xmin, xmax, ymin, ymax) [m] for the guard (None: no box);
    n_max_ratio: guard on n*/n0; u_max_guard [m s-1].
    free_surface: detect free-surface particles (False for a closed, full box: no Dirichlet
    pressure anywhere). divergence: velocity divergence of the PPE source — "plain" (Eq. 2
    vector form, default), "corrected" (:func:`pool.numerics.mps.vector_divergence_corrected`, exact
    for linear fields on any arrangement) or "interior" (corrected for particles whose
    neighbours within re_n are all FLUID, plain next to walls); in a Lagrangian cavity the
    particles are sheared into an anisotropic arrangement where the plain divergence of the
    shear flow is wrong by an l0-independent factor (pool.validation.cavity_3_3).
    lattice: the arrangement that fixes n0 and λ (:func:`pool.numerics.mps.lattice_constants`):
    "square" (default, the pool's plate) or "hexagonal" (same area l0² per particle).
    gamma_scaling: "none" (γ every step) or "courant": γ min(1, u_max Δt/(courant l0)),
    u_max the largest FLUID speed at the start of the step — the density term relaxes a
    density error over a fixed advective time instead of a fixed number of steps, which
    matters where Δt is not Courant-limited (the cavity's conduction-limited step made the
    fixed-γ kicks grow as 1/l0; pool.validation.cavity_3_3 module docstring).
    """

    l0: float
    rho: float = 1000.0
    gravity: tuple = (0.0, -9.81)
    re_n_factor: float = 2.1
    re_lap_factor: float = 3.1
    beta: float = 0.97
    beta_low: float = 0.8
    f_min: float = 0.35
    surface_detector: str = "asymmetry"
    gamma: float = 0.01
    div_weight: float = 1.0
    wall_surface: int = 1
    compressibility: float = 0.45e-9
    ppe_rtol: float = 1e-6
    ppe_maxiter: int = 5000
    ppe_preconditioner: str = "mdilu"
    mdilu_omega: float = 1.0
    milu_omega: float = 0.95
    milu_drop: float = 0.3
    milu_reuse_steps: int = 10
    viscosity: str = "implicit"
    visc_rtol: float = 1e-10
    visc_implicit_min: float = 1e-3
    gradient: str = "corrected"
    det_min: float = 0.1
    clamp_negative_pressure: bool = True
    col_dist_factor: float = 0.9
    restitution: float = 0.2
    skin_factor: float = 0.5
    dt_max: float = 1e-3
    courant: float = 0.2
    domain: tuple | None = None
    n_max_ratio: float = 3.0
    u_max_guard: float = 1e3
    free_surface: bool = True
    divergence: str = "plain"
    gamma_scaling: str = "none"
    lattice: str = "square"
    re_n: float = field(init=False)
    re_lap: float = field(init=False)
    n0_n: float = field(init=False)
    n0_lap: float = field(init=False)
    lam_lap: float = field(init=False)

    def __post_init__(self):
        if not self.l0 > 0:
            raise ValueError(f"FlowParams.l0 must be positive, got {self.l0}")
        if not self.rho > 0:
            raise ValueError(f"FlowParams.rho must be positive, got {self.rho}")
        if self.viscosity not in ("implicit", "explicit"):
            raise ValueError(f"FlowParams.viscosity must be 'implicit' or 'explicit', got {self.viscosity!r}")
        if self.gradient not in ("corrected", "min", "symmetric"):
            raise ValueError("FlowParams.gradient must be 'corrected', 'min' or 'symmetric', "
                             f"got {self.gradient!r}")
        if not (0 < self.ppe_rtol < 1):
            raise ValueError(f"FlowParams.ppe_rtol must be in (0, 1), got {self.ppe_rtol}")
        if self.ppe_preconditioner not in ("mdilu", "milu_sparse", "milu", "jacobi"):
            raise ValueError("FlowParams.ppe_preconditioner must be 'mdilu', 'milu_sparse', "
                             "'milu' or 'jacobi', "
                             f"got {self.ppe_preconditioner!r}")
        if self.divergence not in ("plain", "corrected", "interior"):
            raise ValueError("FlowParams.divergence must be 'plain', 'corrected' or 'interior', "
                             f"got {self.divergence!r}")
        if self.gamma_scaling not in ("none", "courant"):
            raise ValueError("FlowParams.gamma_scaling must be 'none' or 'courant', "
                             f"got {self.gamma_scaling!r}")
        if self.re_lap_factor < self.re_n_factor:
            raise ValueError("FlowParams.re_lap_factor must be >= re_n_factor")
        self.gravity = (float(self.gravity[0]), float(self.gravity[1]))
        self.re_n = self.re_n_factor * self.l0
        self.re_lap = self.re_lap_factor * self.l0
        if self.lattice not in LATTICES:
            raise ValueError(f"FlowParams.lattice must be one of {LATTICES}, got {self.lattice!r}")
        self.n0_n, _ = lattice_constants(self.re_n, self.l0, lattice=self.lattice)
        self.n0_lap, self.lam_lap = lattice_constants(self.re_lap, self.l0,
                                                      lattice=self.lattice)


@dataclass
class FlowStepInfo:
    """Diagnostics of one step: dt [s], PPE iterations and relative residual, viscous
    iterations, number of free-surface particles, whether the neighbour list was rebuilt."""

    dt: float
    ppe_iterations: int
    ppe_residual: float
    visc_iterations: int
    n_surface: int
    rebuilt: bool


@nb.njit(cache=True)
def _explicit_velocity(vel, kind, extra, gx, gy, dt):
    """u* = u + Δt (g + a_extra) for FLUID; SOLID velocities set to 0; others kept."""
    n = vel.shape[0]
    out = vel.copy()
    for i in range(n):
        if kind[i] == FLUID:
            out[i, 0] = vel[i, 0] + dt * (gx + extra[i, 0])
            out[i, 1] = vel[i, 1] + dt * (gy + extra[i, 1])
        elif kind[i] == SOLID:
            out[i, 0] = 0.0
            out[i, 1] = 0.0
    return out


@nb.njit(cache=True)
def _move(pos, vel, kind, dt):
    """r + Δt u for FLUID particles (others stay)."""
    out = pos.copy()
    for i in range(pos.shape[0]):
        if kind[i] == FLUID:
            out[i, 0] += dt * vel[i, 0]
            out[i, 1] += dt * vel[i, 1]
    return out


@nb.njit(cache=True)
def _update_pair(u, r, b, su, sr, kind, fluid_only):
    """(u + su b, r + sr b): :func:`_add_scaled` of both arrays in one pass; with
    ``fluid_only`` r moves for FLUID rows only (as :func:`_move` does)."""
    n = u.shape[0]
    uo = u.copy()
    ro = r.copy()
    for i in range(n):
        uo[i, 0] += su * b[i, 0]
        uo[i, 1] += su * b[i, 1]
        if fluid_only and kind[i] != FLUID:
            continue
        ro[i, 0] += sr * b[i, 0]
        ro[i, 1] += sr * b[i, 1]
    return uo, ro


@nb.njit(cache=True)
def _add_scaled(a, b, s):
    """a + s b (new array)."""
    out = a.copy()
    for i in range(a.shape[0]):
        out[i, 0] += s * b[i, 0]
        out[i, 1] += s * b[i, 1]
    return out


class FlowWorkspace:
    """Per-run scratch of the flow step: Verlet neighbour list, diagnostics and timers.

    The neighbour list holds all pairs within ``re_lap + skin`` of the positions it was
    built at; it is rebuilt when any particle has moved more than skin/2 since (so every
    pair within ``re_lap`` at the current positions is in it).
    """

    def __init__(self, params: FlowParams):
        self.params = params
        self.radius = params.re_lap + params.skin_factor * params.l0
        self.half_skin = 0.5 * params.skin_factor * params.l0
        self.ref_pos = None
        self.indptr = None
        self.indices = None
        self.order = None
        self.milu_cache = None
        self.n_factorizations = 0
        self.n_rebuilds = 0
        self.step = 0
        self.number_density = None
        self.surface = None
        self.timers = {"neighbors": 0.0, "ppe_assembly": 0.0, "ppe_solve": 0.0, "rest": 0.0}

    def update_neighbors(self, pos) -> bool:
        """Make the cached list valid for ``pos``; returns True if it was rebuilt."""
        t0 = time.perf_counter()
        rebuilt = False
        if (self.ref_pos is None or self.ref_pos.shape != pos.shape
                or _max_displacement(pos, self.ref_pos) > self.half_skin):
            build = (_neighbor_list_and_order_parallel if use_threads(pos.shape[0])
                     else _neighbor_list_and_order)
            self.indptr, self.indices, self.order = build(pos, self.radius)
            self.ref_pos = pos.copy()
            self.n_rebuilds += 1
            rebuilt = True
        self.timers["neighbors"] += time.perf_counter() - t0
        return rebuilt

    def reset_timers(self):
        for k in self.timers:
            self.timers[k] = 0.0


@nb.njit(cache=True)
def _near_wall(kind, indptr, indices):
    """True for particles that are not FLUID or have a non-FLUID neighbour in the list."""
    n = kind.shape[0]
    out = np.zeros(n, dtype=np.bool_)
    for i in range(n):
        if kind[i] != FLUID:
            out[i] = True
            continue
        for k in range(indptr[i], indptr[i + 1]):
            if kind[indices[k]] != FLUID:
                out[i] = True
                break
    return out


def ppe_divergence(p, vel, pos, kind, indptr, indices):
    """Velocity divergence [s-1] of the PPE source as ``p.divergence`` names it (FlowParams);
    ``indptr``/``indices``: pairs within re_n at ``pos``."""
    vel = np.ascontiguousarray(vel)
    if p.divergence == "plain":
        return vector_divergence(vel, pos, indptr, indices, p.re_n, p.n0_n)
    div = vector_divergence_corrected(vel, pos, indptr, indices, p.re_n, p.n0_n)
    if p.divergence == "interior":
        plain = vector_divergence(vel, pos, indptr, indices, p.re_n, p.n0_n)
        div = np.where(_near_wall(kind, indptr, indices), plain, div)
    return div


def density_gamma(p, vel, kind, dt):
    """Weight γ of the number-density term of the PPE source for a step of ``dt`` [s]
    (``p.gamma_scaling``, FlowParams)."""
    if p.gamma_scaling == "none":
        return p.gamma
    fl = kind == FLUID
    umax = float(np.sqrt((vel[fl] ** 2).sum(axis=1).max())) if fl.any() else 0.0
    return p.gamma * min(1.0, umax * dt / (p.courant * p.l0))


def _as_nu(nu, n):
    if nu is None:
        return np.full(n, 1.0e-6)
    if np.isscalar(nu):
        return np.full(n, float(nu))
    nu = np.ascontiguousarray(nu, dtype=np.float64)
    if nu.shape != (n,):
        raise ValueError(f"nu must be a scalar or have shape ({n},), got {nu.shape}")
    return nu


def solve_ppe(a_ptr, a_idx, a_val, b, x0, idx, p, ws, parts=None):
    """Solve the assembled PPE A x = b [Pa] with the preconditioned CG that
    ``p.ppe_preconditioner`` names (relative tolerance ``p.ppe_rtol`` on the true residual,
    warm start ``x0``). For "milu" the MILU(0) factors are kept in ``ws.milu_cache`` and
    reused for up to ``p.milu_reuse_steps`` solves while the unknown set ``idx`` is
    unchanged. ``parts``: for "mdilu", the split of A and its modified D-ILU diagonal,
    ``(split, d)`` from :func:`pool.numerics.ppe.assemble_ppe_split` (None: split here).
    Returns ``(x, iterations, relative_residual)``.
    """
    if p.ppe_preconditioner == "mdilu":
        if parts is not None:
            return pcg_mdilu_split(a_ptr, a_idx, a_val, b, x0, p.ppe_rtol, p.ppe_maxiter,
                                   p.mdilu_omega, parts[0], parts[1])
        return pcg_mdilu(a_ptr, a_idx, a_val, b, x0, p.ppe_rtol, p.ppe_maxiter, p.mdilu_omega)
    if p.ppe_preconditioner == "milu_sparse":
        return pcg_milu_sparse(a_ptr, a_idx, a_val, b, x0, p.ppe_rtol, p.ppe_maxiter,
                               p.milu_omega, p.milu_drop)
    if p.ppe_preconditioner == "milu":
        pc = ws.milu_cache
        if (pc is None or pc[5] >= p.milu_reuse_steps or pc[0].shape != idx.shape
                or not np.array_equal(pc[0], idx)):
            s_idx, f, dpos = milu0(a_ptr, a_idx, a_val, p.milu_omega)
            pc = [idx, a_ptr, s_idx, f, dpos, 0]
            ws.milu_cache = pc
            ws.n_factorizations += 1
        pc[5] += 1
        return pcg_preconditioned(a_ptr, a_idx, a_val, b, x0, p.ppe_rtol, p.ppe_maxiter,
                                  pc[1], pc[2], pc[3], pc[4])
    return pcg_jacobi(a_ptr, a_idx, a_val, b, x0, p.ppe_rtol, p.ppe_maxiter)


def flow_step(state: Particles, params: FlowParams, dt: float, ws: FlowWorkspace,
              nu=1.0e-6, extra_accel=None, surface_pressure=None) -> FlowStepInfo:
    """Advance ``state`` by one MPS step of ``dt`` [s] (algorithm in the module docstring).

    Raises :class:`FlowDivergence` (state untouched) if the result fails the guard.
    """
    t_start = time.perf_counter()
    tn0 = ws.timers["neighbors"]
    p = params
    n = state.n
    kind = state.kind
    threads = use_threads(n)
    nu = _as_nu(nu, n)
    if extra_accel is None:
        extra = np.zeros((n, 2))
    else:
        extra = np.ascontiguousarray(extra_accel, dtype=np.float64)
        if extra.shape != (n, 2):
            raise ValueError(f"extra_accel must have shape ({n}, 2), got {extra.shape}")
    if surface_pressure is None:
        p_dir = np.zeros(n)
    else:
        p_dir = np.ascontiguousarray(surface_pressure, dtype=np.float64)
        if p_dir.shape != (n,):
            raise ValueError(f"surface_pressure must have shape ({n},), got {p_dir.shape}")

    dom = np.asarray(p.domain if p.domain is not None else (-np.inf, np.inf, -np.inf, np.inf),
                     dtype=np.float64)
    # the incoming state must itself be sane (e.g. a NaN slipped in by another module)
    code, bad = check_flow_state(state.pos, state.vel, state.pressure, kind,
                                 np.zeros(n), p.n0_n, p.n_max_ratio, dom, p.u_max_guard)
    raise_if_bad(code, bad, ws.step, state.pos, state.vel, state.pressure, kind,
                 np.zeros(n), state)
    rebuilt = ws.update_neighbors(state.pos)
    ip, ix = ws.indptr, ws.indices
    gamma = density_gamma(p, state.vel, kind, dt)

    # 1-2: explicit terms, viscosity
    u1 = _explicit_velocity(state.vel, kind, extra, p.gravity[0], p.gravity[1], dt)
    visc_it = 0
    nu_max = float(nu.max()) if n else 0.0
    d_visc = nu_max * dt / (p.l0 * p.l0)
    if nu_max == 0.0:                   # inviscid, or the caller passes ν∇²u in extra_accel
        u2 = u1
    elif p.viscosity == "implicit" and d_visc >= p.visc_implicit_min:
        u2, visc_it = implicit_viscosity(u1, state.pos, kind, nu, ip, ix, p.re_lap,
                                         p.n0_lap, p.lam_lap, dt, p.visc_rtol, 200)
    else:
        visc = viscous_acceleration_parallel if threads else viscous_acceleration
        av = visc(state.vel, state.pos, kind, nu, ip, ix, p.re_lap, p.n0_lap, p.lam_lap)
        u2 = _add_scaled(u1, av, dt)
    # 3: temporary positions, collision guard
    r1 = _move(state.pos, u2, kind, dt)
    rebuilt |= ws.update_neighbors(r1)
    ip, ix = ws.indptr, ws.indices
    collide = collision_velocity_change_parallel if threads else collision_velocity_change
    dv = collide(r1, u2, kind, ip, ix, p.col_dist_factor * p.l0, p.restitution)
    u2, r1 = _update_pair(u2, r1, dv, 1.0, dt, kind, True)
    rebuilt |= ws.update_neighbors(r1)
    ip, ix = ws.indptr, ws.indices
    # 4: pairs within re_n at r*, number density (and the plain divergence) on them in one
    # pass; free surface
    plain = p.divergence == "plain"
    jp, jx, nd, div, w_n, w_lap = filtered_density_divergence(u2, r1, ip, ix, p.re_n, p.n0_n,
                                                              plain, kind, p.re_lap, DUMMY)
    if p.free_surface:
        surf = detect_free_surface(r1, kind, nd, jp, jx, p.re_n, p.n0_n, p.beta, p.beta_low,
                                   p.f_min, p.wall_surface, p.surface_detector)
    else:
        surf = np.zeros(n, dtype=np.int8)
    if not plain:
        div = ppe_divergence(p, u2, r1, kind, jp, jx)
    src = ppe_source(div, nd, p.n0_n, dt, gamma, p.div_weight)
    t_asm = time.perf_counter()
    parts = None
    if p.ppe_preconditioner == "mdilu":    # the solver's split written in the same pass
        idx, a_ptr, a_idx, a_val, b, parts, d_ilu = assemble_ppe_split(
            r1, kind, surf, p_dir, src, ip, ix, p.re_lap, p.n0_lap, p.lam_lap, p.rho,
            p.compressibility, dt, ws.order, w_lap, p.mdilu_omega)
        parts = (parts, d_ilu)
    else:
        idx, a_ptr, a_idx, a_val, b = assemble_ppe(r1, kind, surf, p_dir, src, ip, ix,
                                                   p.re_lap, p.n0_lap, p.lam_lap, p.rho,
                                                   p.compressibility, dt, ws.order)
    t_sol = time.perf_counter()
    x0 = gather_unknowns(state.pressure, idx, b.shape[0])
    x, ppe_it, ppe_res = solve_ppe(a_ptr, a_idx, a_val, b, x0, idx, p, ws, parts)
    t_end_sol = time.perf_counter()
    pres = scatter_pressure(x, idx, kind, p_dir, p.clamp_negative_pressure)
    # 6: pressure correction
    if p.gradient == "corrected":
        grad = (pressure_gradient_corrected_w_parallel if threads
                else pressure_gradient_corrected_w)
        gp = grad(pres, r1, kind, jp, jx, p.re_n, p.n0_n, p.det_min, w_n)
    elif p.gradient == "min":
        gp = pressure_gradient_min(pres, r1, kind, jp, jx, p.re_n, p.n0_n)
    else:
        gp = pressure_gradient_symmetric(pres, r1, kind, jp, jx, p.re_n, p.n0_n)
    u3, r2 = _update_pair(u2, r1, gp, -dt / p.rho, -dt * dt / p.rho, kind, False)
    # 7: guard and commit
    code, bad = check_flow_state(r2, u3, pres, kind, nd, p.n0_n, p.n_max_ratio, dom,
                                 p.u_max_guard)
    raise_if_bad(code, bad, ws.step, r2, u3, pres, kind, nd, state)
    state.pos = r2
    state.vel = u3
    state.pressure = pres
    ws.number_density = nd
    ws.surface = surf
    ws.step += 1
    t_stop = time.perf_counter()
    ws.timers["ppe_assembly"] += t_sol - t_asm
    ws.timers["ppe_solve"] += t_end_sol - t_sol
    ws.timers["rest"] += ((t_stop - t_start) - (t_end_sol - t_asm)
                          - (ws.timers["neighbors"] - tn0))
    return FlowStepInfo(dt=float(dt), ppe_iterations=int(ppe_it), ppe_residual=float(ppe_res),
                        visc_iterations=int(visc_it), n_surface=int(surf.sum()),
                        rebuilt=bool(rebuilt))
