"""Arc forces on the weld-pool surface (paper §2.4): arc pressure, arc shear (Eq. 25 or traction).

Which particles: the arc acts on the *outermost* FLUID surface particles that face the arc
and belong to the liquid body, ``mask = outermost & receives & liquid_body``: outermost by
the empty-cone test of :func:`pool.physics.surface_tension.outermost_surface`, facing the arc by
:func:`pool.physics.thermal.top_surface_particles` (no material particle above within the column of
width l0), in the liquid body by :func:`liquid_body` (at least
:data:`pool.scheme.weld.BODY_MIN_LIQUID_NEIGHBOURS` liquid neighbours within r_e = 2.1 l0: not a lone
molten particle on the solid or a detached droplet). Solid particles are immobile, so a load
on them would do nothing. ``surface_forces.load_particles = "top_surface"`` also loads every
heated top-surface particle of the liquid body (:func:`loaded_particles`; docs/model.md R3).

Arc pressure (§2.4: "a pressure of zero was assigned to the outermost surface particle.
However, the calculated arc pressure was applied to the outermost surface particle"), config
``arc_forces.pressure_particles`` (docs/model.md R1):

* ``"traction"`` (default, :func:`arc_pressure_traction_acceleration`): every free-surface
  particle keeps the zero gauge in the PPE, and the loaded outermost particles get the
  equivalent normal traction −p_arc n, i.e. a = p_arc/(ρ l0) along the inward normal;
* ``"outermost"`` (§2.4 literally, :func:`arc_dirichlet_pressure`): p_arc(r) [Pa, gauge] is
  the PPE Dirichlet value of the loaded particles, 0 for every other surface particle. The
  layer just below also has the zero gauge, so the data jump by p_arc across one spacing and
  push the outermost particles outward (they are ejected);
* ``"surface"`` (:func:`arc_side_pressure`): every free-surface particle on the arc side
  takes its local p_arc(x) as its Dirichlet value; the minimum-pressure gradient of a
  one-sided neighbourhood then gives a spurious outward acceleration (p_i − p_min)/(ρ l0).

Arc shear, config ``arc_forces.shear_model`` (docs/model.md R2):

* ``"traction"`` (default when the arc file has ``anode_shear_stress``): the arc model's own
  anode shear stress τ(r) [Pa] (μ ∂u_r/∂z at the anode) as a surface traction: τ·l0 per unit
  depth on a particle of mass ρ l0², an acceleration τ/(ρ l0) along the surface tangent,
  pointing away from the arc axis where τ > 0 (:func:`shear_traction_acceleration`);
* ``"eq25"``: the paper's virtual velocity, Eq. 25, as printed

      u*_liquid = (ρ_gas/ρ_liquid) ν_gas (u_arc − u^k_liquid) / r0 · Δt,

  whose right-hand side has units m² s-1, not m s-1: one factor 1/r0 is missing. The reading
  used is the velocity change of a surface particle (thickness r0, mass per unit area
  ρ_l r0) under the gas shear stress τ = μ_gas (u_arc − u)/r0 across the distance r0 between
  the particle and the gas node above it,

      Δu = τ/(ρ_l r0) Δt = (ρ_gas/ρ_l) ν_gas (u_arc − u) / r0² · Δt,     ρ_gas ν_gas = μ_gas,

  returned by :func:`eq25_shear_acceleration` as Δu/Δt [m s-2] for the flow step's explicit
  stage; only the component tangential to the surface acts. u_arc is the arc gas velocity
  interpolated bilinearly off the background lattice (Eqs. 23–24,
  :meth:`coupling.adapter.ArcSurfaceLoad.velocity`) one spacing r0 *above* the particle (the
  arc model's anode is no-slip, so u_arc = 0 on the anode plane itself). The lattice is laid
  over the initial surface (y = 0); points below it take the lattice's z = 0 row.

Units: SI (positions m, velocities m s-1, pressure and stress Pa, density kg m-3, dynamic
viscosity Pa s, accelerations m s-2). Kernels are ``@njit(cache=True)`` pure functions, serial
gather form.
"""
from __future__ import annotations

import numba as nb
import numpy as np

SHEAR_MODELS = ("traction", "eq25", "none")


@nb.njit(cache=True)
def arc_loaded_particles(outer, receives, kind_fluid_mask):
    """int8 mask of the particles the arc acts on: outermost, facing the arc, FLUID."""
    n = outer.shape[0]
    out = np.zeros(n, dtype=np.int8)
    for i in range(n):
        if outer[i] != 0 and receives[i] != 0 and kind_fluid_mask[i] != 0:
            out[i] = 1
    return out


def loaded_particles(outer, receives, body, mode):
    """int8 mask of the liquid particles that carry the Marangoni force and the arc loads
    (``surface_forces.load_particles``): "outermost" — the outermost particles of Eq. 20's
    test in the liquid body; "top_surface" — those and every particle of the liquid body that
    receives the arc heat (the top of its column), so that the loaded surface is the heated
    one where the outermost test misses particles in notches of a ragged surface."""
    if mode == "outermost":
        sel = (outer != 0) & (body != 0)
    elif mode == "top_surface":
        sel = ((outer != 0) | (receives != 0)) & (body != 0)
    else:
        raise ValueError(f"load_particles must be 'outermost' or 'top_surface', got {mode!r}")
    return sel.astype(np.int8)


@nb.njit(cache=True)
def liquid_body(pos, kind_fluid_mask, indptr, indices, re, min_neighbours):
    """int8 mask of FLUID particles with at least ``min_neighbours`` FLUID neighbours closer
    than ``re`` [m]: particles that belong to the melt pool, not a lone liquid particle
    skating on the solid surface or a detached droplet.

    Reason: the arc loads of §2.4 act on the pool's surface. A single molten particle on the
    solid (the first to melt, or one carried out of the pool) has no liquid below it to pass
    the shear on; at the pool's resolution its only resistance is the viscous coupling to
    the solid over one spacing, so the arc shear would slide it over the cold plate (or keep
    accelerating a detached droplet). With r_e = 2.1 l0 an interior lattice particle has 12
    neighbours, a particle of a flat liquid surface 7, one of a single molten layer on the
    solid at most 4; the weld loop uses 5 (:data:`pool.scheme.weld.BODY_MIN_LIQUID_NEIGHBOURS`).
    """
    n = pos.shape[0]
    out = np.zeros(n, dtype=np.int8)
    r2 = re * re
    for i in range(n):
        if kind_fluid_mask[i] == 0:
            continue
        m = 0
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            if kind_fluid_mask[j] == 0:
                continue
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            if dx * dx + dy * dy < r2:
                m += 1
        if m >= min_neighbours:
            out[i] = 1
    return out


@nb.njit(cache=True)
def arc_dirichlet_pressure(mask, p_arc):
    """PPE Dirichlet pressure [Pa] of paper §2.4: p_arc on loaded (outermost) particles, 0
    on every other particle (so other surface particles keep the usual zero gauge)."""
    n = mask.shape[0]
    out = np.zeros(n)
    for i in range(n):
        if mask[i] != 0:
            out[i] = p_arc[i]
    return out


@nb.njit(cache=True)
def arc_side_pressure(pos, material, p_arc, y_cut):
    """PPE Dirichlet pressure [Pa] for ``pressure_particles = "surface"``: p_arc(x_i) for every
    material particle above ``y_cut`` [m] (the arc side of the plate), 0 below. Only the
    particles the flow step flags as free surface use their value, so this is the arc pressure
    as the boundary value of the whole exposed top surface (the plate's bottom stays at 0)."""
    n = pos.shape[0]
    out = np.zeros(n)
    for i in range(n):
        if material[i] != 0 and pos[i, 1] > y_cut:
            out[i] = p_arc[i]
    return out


@nb.njit(cache=True)
def arc_pressure_traction_acceleration(p_arc, normal, mask, rho, l0):
    """Arc pressure as a normal surface traction [m s-2], (N, 2): a_i = p_arc,i/(ρ l0) n_i
    (``pressure_particles = "traction"``, module docstring).

    The boundary condition p = p_arc on the free surface is, for the momentum of the surface
    layer, the load −p_arc n_out per unit area: force p_arc l0 per unit depth on an outermost
    particle of mass ρ l0² per unit depth, along the inward unit normal ``normal``. Masked
    particles only; ``p_arc`` [Pa, gauge], ρ [kg m-3], l0 [m].
    """
    n = p_arc.shape[0]
    out = np.zeros((n, 2))
    c = 1.0 / (rho * l0)
    for i in range(n):
        if mask[i] == 0:
            continue
        out[i, 0] = c * p_arc[i] * normal[i, 0]
        out[i, 1] = c * p_arc[i] * normal[i, 1]
    return out


@nb.njit(cache=True, inline="always")
def _tangent(nx, ny):
    """Unit tangent of a surface with inward normal (nx, ny), oriented with t_x >= 0."""
    tx = -ny
    ty = nx
    if tx < 0.0 or (tx == 0.0 and ty < 0.0):
        tx = -tx
        ty = -ty
    return tx, ty


@nb.njit(cache=True)
def eq25_shear_acceleration(vel, u_arc, normal, mask, mu_gas, rho_liquid, l0):
    """Arc drag of paper Eq. 25 (dimensionally corrected, module docstring) [m s-2], (N, 2).

    a_i = (μ_gas/ρ_liquid) ((u_arc,i − u_i)·t_i) t_i / l0² on masked particles, t_i the unit
    surface tangent from the inward normal ``normal``; 0 elsewhere. ``u_arc`` (N, 2) [m s-1]
    is the arc velocity one spacing above each particle; μ_gas [Pa s] = ρ_gas ν_gas.
    """
    n = vel.shape[0]
    out = np.zeros((n, 2))
    c = mu_gas / (rho_liquid * l0 * l0)
    for i in range(n):
        if mask[i] == 0:
            continue
        nx = normal[i, 0]
        ny = normal[i, 1]
        if nx == 0.0 and ny == 0.0:
            continue
        tx, ty = _tangent(nx, ny)
        du = (u_arc[i, 0] - vel[i, 0]) * tx + (u_arc[i, 1] - vel[i, 1]) * ty
        out[i, 0] = c * du * tx
        out[i, 1] = c * du * ty
    return out


@nb.njit(cache=True)
def shear_traction_acceleration(tau_x, normal, mask, rho, l0):
    """Arc shear stress as a surface traction [m s-2], (N, 2): a_i = τ_i/(ρ l0) t_i.

    ``tau_x`` [Pa]: the traction's signed magnitude along the tangent oriented towards +x
    (``ArcSurfaceLoad.shear_stress``: sign(x − x_arc) τ(r), outward for τ > 0); masked
    particles only. Force per unit depth τ l0 on a particle of mass ρ l0² per unit depth.
    """
    n = tau_x.shape[0]
    out = np.zeros((n, 2))
    c = 1.0 / (rho * l0)
    for i in range(n):
        if mask[i] == 0:
            continue
        nx = normal[i, 0]
        ny = normal[i, 1]
        if nx == 0.0 and ny == 0.0:
            continue
        tx, ty = _tangent(nx, ny)
        out[i, 0] = c * tau_x[i] * tx
        out[i, 1] = c * tau_x[i] * ty
    return out


def arc_sample_points(pos, mask, l0):
    """(x, y) [m] where Eq. 25 samples the arc velocity: one spacing above each masked particle."""
    idx = np.nonzero(mask)[0]
    return idx, pos[idx, 0].copy(), pos[idx, 1] + l0


@nb.njit(cache=True)
def csf_arc_traction_force(p_arc, tau_x, normal, delta, vol):
    """The arc's pressure and shear as a continuum surface traction on each band particle
    [N m-1] (§2.4 loads through the surface delta of Brackbill, Kothe & Zemach 1992):
    F_i = (−p_i n̂_i + τ_i (I − n̂_i n̂_i)·e_x) δ_i V, with p the arc pressure [Pa] and τ the
    anode shear stress [Pa] along +x (radially outward) read at the particle's x, n̂ the
    outward unit normal, δ_s [m-1] and V [m²]; on a flat surface the integrals over the band
    are ∫p dx and ∫τ dx. (N, 2)."""
    n = delta.shape[0]
    out = np.zeros((n, 2))
    for i in range(n):
        if delta[i] == 0.0:
            continue
        nx = normal[i, 0]
        ny = normal[i, 1]
        s = delta[i] * vol
        # (I − n n)·e_x = (1 − nx², −nx ny)
        out[i, 0] = s * (-p_arc[i] * nx + tau_x[i] * (1.0 - nx * nx))
        out[i, 1] = s * (-p_arc[i] * ny - tau_x[i] * nx * ny)
    return out
