"""Viscous term ν∇²u of the momentum equation (paper Eq. 1 with the Laplacian Eq. 3).

Temperature-dependent viscosity enters as a per-particle kinematic viscosity ``nu`` [m² s-1]
(the caller evaluates ν(T) = μ(T)/ρ, e.g. Assael et al. 2006 for liquid iron). The pair
value is the harmonic mean

    ν_ij = 2 ν_i ν_j / (ν_i + ν_j)          (FLUID–FLUID pairs)

which is symmetric (so the implicit matrix is SPD and the viscous pair forces conserve
momentum) and is the series-resistance average of two layers, dominated by the less viscous
partner (the same reasoning as the paper's reciprocal average for conductivity, Eq. 15).
For a FLUID particle next to an immobile one (WALL, SOLID, DUMMY) ν_ij = ν_i and the
immobile particle's stored velocity (0 for a wall) is a Dirichlet value: no slip.

Implicit form (the paper: "the viscosity term is determined by an implicit method"):

    u**_i − Δt (2d/(n0 λ)) Σ_j ν_ij w_ij (u**_j − u**_i) = u*_i

for the FLUID particles, solved per velocity component with the Jacobi-PCG of
:mod:`pool.numerics.ppe` (the same SPD matrix for both components). Explicit form:
a_i = (2d/(n0 λ)) Σ_j ν_ij w_ij (u_j − u_i) [m s-2], stable for Δt ≤ c l0²/ν_max
(see :mod:`pool.numerics.timestep`).
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from .linear_solvers import pcg_jacobi
from .mps import weight
from .particles import FLUID
from .ppe import csr_row_pointer


@nb.njit(cache=True, inline="always")
def pair_viscosity(nu_i, nu_j):
    """Harmonic mean 2 ν_i ν_j/(ν_i + ν_j) [m² s-1] (0 if both are 0)."""
    s = nu_i + nu_j
    if s <= 0.0:
        return 0.0
    return 2.0 * nu_i * nu_j / s


@nb.njit(cache=True, inline="always")
def _viscous_row(i, vel, pos, kind, nu, indptr, indices, re, r2_skip):
    """Σ_j ν_ij w_ij (u_j − u_i) of FLUID particle i (both components)."""
    ax = 0.0
    ay = 0.0
    xi = pos[i, 0]
    yi = pos[i, 1]
    ui = vel[i, 0]
    vi = vel[i, 1]
    nui = nu[i]
    for k in range(nb.uint64(indptr[i]), nb.uint64(indptr[i + 1])):
        j = nb.uint64(indices[k])
        dx = pos[j, 0] - xi
        dy = pos[j, 1] - yi
        r2 = dx * dx + dy * dy
        if r2 > r2_skip:
            continue
        w = weight(math.sqrt(r2), re)
        if w == 0.0:
            continue
        nuj = nu[j]
        # equal viscosities: the harmonic mean is ν_i itself (no division)
        nij = nui if (kind[j] != FLUID or nuj == nui) else pair_viscosity(nui, nuj)
        ax += nij * w * (vel[j, 0] - ui)
        ay += nij * w * (vel[j, 1] - vi)
    return ax, ay


@nb.njit(cache=True)
def viscous_acceleration(vel, pos, kind, nu, indptr, indices, re, n0, lam):
    """Explicit viscous acceleration (N, 2) [m s-2] of FLUID particles (module docstring)."""
    n = pos.shape[0]
    a = np.zeros((n, 2))
    c = 4.0 / (n0 * lam)
    # pairs with r² above this bound have r > re (w = 0, skipped anyway): tested before
    # the square root and the weight's division, which the cached list's skin pairs would
    # otherwise pay for nothing
    r2_skip = re * re * (1.0 + 1e-12)
    for i in range(n):
        if kind[i] != FLUID:
            continue
        ax, ay = _viscous_row(i, vel, pos, kind, nu, indptr, indices, re, r2_skip)
        a[i, 0] = c * ax
        a[i, 1] = c * ay
    return a


@nb.njit(cache=True, parallel=True)
def viscous_acceleration_parallel(vel, pos, kind, nu, indptr, indices, re, n0, lam):
    """:func:`viscous_acceleration` over numba's threads (a gather: each particle writes
    its own row, so the result is bitwise the serial one)."""
    n = pos.shape[0]
    a = np.zeros((n, 2))
    c = 4.0 / (n0 * lam)
    r2_skip = re * re * (1.0 + 1e-12)
    for i in nb.prange(n):
        if kind[i] != FLUID:
            continue
        ax, ay = _viscous_row(i, vel, pos, kind, nu, indptr, indices, re, r2_skip)
        a[i, 0] = c * ax
        a[i, 1] = c * ay
    return a


@nb.njit(cache=True)
def implicit_viscosity(vel, pos, kind, nu, indptr, indices, re, n0, lam, dt, rtol, maxiter):
    """Solve the implicit viscous step for FLUID particles; returns (u** (N, 2), iterations).

    ``vel`` holds u* for fluid particles and the (Dirichlet) velocity of the others.
    """
    n = pos.shape[0]
    c = 4.0 / (n0 * lam) * dt
    idx = np.full(n, -1, dtype=np.int64)
    m = 0
    for i in range(n):
        if kind[i] == FLUID:
            idx[i] = m
            m += 1
    a_ptr = csr_row_pointer(pos, indptr, indices, idx, m, re)
    a_idx = np.empty(a_ptr[m], dtype=np.int64)
    a_val = np.empty(a_ptr[m])
    bx = np.empty(m)
    by = np.empty(m)
    x0 = np.empty(m)
    y0 = np.empty(m)
    for i in range(n):
        r = idx[i]
        if r < 0:
            continue
        p = a_ptr[r]
        a_idx[p] = r
        p += 1
        diag = 1.0
        rx = vel[i, 0]
        ry = vel[i, 1]
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            r2 = dx * dx + dy * dy
            if not r2 < re * re:  # same test as pass 1 (also false for NaN)
                continue
            w = weight(math.sqrt(r2), re)
            if idx[j] >= 0:
                f = c * pair_viscosity(nu[i], nu[j]) * w
                a_idx[p] = idx[j]
                a_val[p] = -f
                p += 1
            else:
                f = c * nu[i] * w
                rx += f * vel[j, 0]
                ry += f * vel[j, 1]
            diag += f
        a_val[a_ptr[r]] = diag
        bx[r] = rx
        by[r] = ry
        x0[r] = vel[i, 0]
        y0[r] = vel[i, 1]
    ux, itx, _ = pcg_jacobi(a_ptr, a_idx, a_val, bx, x0, rtol, maxiter)
    uy, ity, _ = pcg_jacobi(a_ptr, a_idx, a_val, by, y0, rtol, maxiter)
    out = vel.copy()
    for i in range(n):
        r = idx[i]
        if r >= 0:
            out[i, 0] = ux[r]
            out[i, 1] = uy[r]
    return out, itx + ity


@nb.njit(cache=True, inline="always")
def _solve5(m, b):
    """Solve the 5×5 system m x = b in place (Gaussian elimination, partial pivoting);
    returns x (b overwritten) or all-NaN if m is singular."""
    for c in range(5):
        piv = c
        big = abs(m[c, c])
        for r in range(c + 1, 5):
            if abs(m[r, c]) > big:
                big = abs(m[r, c])
                piv = r
        if big == 0.0:
            b[:] = np.nan
            return b
        if piv != c:
            for k in range(5):
                t = m[c, k]
                m[c, k] = m[piv, k]
                m[piv, k] = t
            for q in range(b.shape[1]):
                t = b[c, q]
                b[c, q] = b[piv, q]
                b[piv, q] = t
        for r in range(c + 1, 5):
            f = m[r, c] / m[c, c]
            if f == 0.0:
                continue
            for k in range(c, 5):
                m[r, k] -= f * m[c, k]
            for q in range(b.shape[1]):
                b[r, q] -= f * b[c, q]
    for c in range(4, -1, -1):
        for q in range(b.shape[1]):
            s = b[c, q]
            for k in range(c + 1, 5):
                s -= m[c, k] * b[k, q]
            b[c, q] = s / m[c, c]
    return b


@nb.njit(cache=True)
def viscous_acceleration_lsq(vel, pos, kind, nu, indptr, indices, re):
    """Explicit viscous acceleration ν_i ∇²u_i (N, 2) [m s-2] of FLUID particles with a
    least-squares (second-order consistent) Laplacian instead of paper Eq. 3.

    For each FLUID particle i the velocity differences to all neighbours j within ``re``
    [m] (any kind; the caller stores the boundary values, e.g. mirror velocities, in the
    non-fluid rows of ``vel``) are fitted, with the MPS weight of paper Eq. 4, by the
    quadratic u_j − u_i ≈ g·r_ij + ½ r_ijᵀ H r_ij (the least-squares MPS of Tamai &
    Koshizuka 2014, "Least squares moving particle semi-implicit method", Comp. Part.
    Mech. 1:277); ∇²u_i = tr H. It is exact for quadratic fields on ANY particle
    arrangement, whereas Eq. 3 with the lattice constants n0, λ is exact only on the
    regular lattice: on a disordered set its error has a part ∝ Σ_j w_ij r_ij·∇u / (n0 λ)
    = O(ε |∇u| / l0) (ε the disorder) that does not vanish as l0 → 0. Constant viscosity
    per particle (ν_i, m² s-1; the form ν∇²u of paper Eq. 1, not ∇·(ν∇u)). Non-FLUID
    rows get 0; a particle with a singular moment matrix (fewer than 5 independent
    neighbours) gets NaN, which the flow step's guard reports.
    """
    n = pos.shape[0]
    a = np.zeros((n, 2))
    m = np.empty((5, 5))
    b = np.empty((5, 2))
    q = np.empty(5)
    for i in range(n):
        if kind[i] != FLUID:
            continue
        m[:, :] = 0.0
        b[:, :] = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            dx = (pos[j, 0] - pos[i, 0]) / re
            dy = (pos[j, 1] - pos[i, 1]) / re
            w = weight(math.sqrt(dx * dx + dy * dy), 1.0)
            if w == 0.0:
                continue
            q[0] = dx
            q[1] = dy
            q[2] = 0.5 * dx * dx
            q[3] = dx * dy
            q[4] = 0.5 * dy * dy
            du = vel[j, 0] - vel[i, 0]
            dv = vel[j, 1] - vel[i, 1]
            for r in range(5):
                wq = w * q[r]
                b[r, 0] += wq * du
                b[r, 1] += wq * dv
                for c in range(r, 5):
                    m[r, c] += wq * q[c]
        for r in range(5):
            for c in range(r):
                m[r, c] = m[c, r]
        x = _solve5(m, b)
        s = nu[i] / (re * re)
        a[i, 0] = s * (x[2, 0] + x[4, 0])
        a[i, 1] = s * (x[2, 1] + x[4, 1])
    return a


# --------------------------------------------------------------------------- surface traction
@nb.njit(cache=True)
def surface_traction_acceleration(force, outer, normal, pos, kind, indptr, indices, re, n0,
                                  lam, rho, l0):
    """Tangential surface tractions as the boundary term of the viscous Laplacian [m s-2],
    (N, 2).

    ``force`` [N m-1 per unit depth], (N, 2): the traction force on each outermost particle
    (``outer`` = 1) — the Marangoni force of Eqs. 21–22, an arc shear stress times l0 —
    with ``normal`` the inward unit normals; ``re`` [m], ``n0``, ``lam`` [m²]: radius and
    lattice constants of the viscous Laplacian (Eq. 3); ρ [kg m-3]; l0 [m].

    Why. A surface stress τ is carried into the liquid by the shear stress μ ∂u/∂n. The MPS
    Laplacian of a particle whose neighbourhood is cut by the free surface is one-sided: for
    a velocity profile linear in depth, u = s d, it returns s c_k / l0 instead of 0 in the
    k-th layer below the surface, with c_k = (2d/(n0 λ)) Σ_j w_kj (r_kj · n) l0, i.e. the
    stress μ s leaving the top cell is spread over the layers within r_e (square lattice,
    r_e = 3.1 l0: c = 0.722, 0.269, 0.009; Σ c_k = 1). A traction put on the outermost
    layer alone (the paper's Eq. 21 force) is then balanced by only 0.722 of the continuum
    stress there, and the top layer slides over the next at 1/0.722 times the continuum
    shear (+13 % in the surface velocity of the thermocapillary layer at h = 12 l0,
    :mod:`pool.validation.thermocapillary`). Here the traction of each outermost particle i
    is shared among the FLUID particles k whose nearest outermost particle (within ``re``)
    is i, in proportion to c_k = max(0, (2d/(n0 λ)) Σ_j w_kj (r_kj · n_i)) l0 (all kinds j,
    as in the Laplacian), normalised over that group. So (a) the total force is the
    paper's: Σ_k m a_k = Σ_i F_i exactly, for any arrangement, and (b) on a flat lattice the
    linear profile u = −(τ/μ) d is an exact discrete steady state of viscosity + traction,
    the continuum stress balance. An outermost particle with no such weight (an isolated
    one) keeps its whole traction.
    """
    n = pos.shape[0]
    owner = np.full(n, -1, dtype=np.int64)
    c = np.zeros(n)
    coef = 4.0 / (n0 * lam) * l0
    for k in range(n):
        if kind[k] != FLUID:
            continue
        if outer[k] != 0:
            owner[k] = k
        else:
            best = re
            for q in range(indptr[k], indptr[k + 1]):
                j = indices[q]
                if outer[j] == 0 or kind[j] != FLUID:
                    continue
                dx = pos[j, 0] - pos[k, 0]
                dy = pos[j, 1] - pos[k, 1]
                r = math.sqrt(dx * dx + dy * dy)
                if r < best:
                    best = r
                    owner[k] = j
        i = owner[k]
        if i < 0:
            continue
        s = 0.0
        for q in range(indptr[k], indptr[k + 1]):
            j = indices[q]
            dx = pos[j, 0] - pos[k, 0]
            dy = pos[j, 1] - pos[k, 1]
            w = weight(math.sqrt(dx * dx + dy * dy), re)
            s += w * (dx * normal[i, 0] + dy * normal[i, 1])
        c[k] = max(0.0, coef * s)
    total = np.zeros(n)
    for k in range(n):
        if owner[k] >= 0:
            total[owner[k]] += c[k]
    a = np.zeros((n, 2))
    m = rho * l0 * l0
    for k in range(n):
        i = owner[k]
        if i < 0:
            continue
        if total[i] > 0.0:
            f = c[k] / total[i] / m
        else:
            f = 1.0 / m if k == i else 0.0
        a[k, 0] = f * force[i, 0]
        a[k, 1] = f * force[i, 1]
    return a
