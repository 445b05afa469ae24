"""Pressure Poisson equation: its source, its unknowns and its sparse assembly (paper Eq. 7).

The PPE (Koshizuka & Oka 1996), written per unit density and with the two standard
stabilisations:

    −(1/ρ) ⟨∇²P⟩_i + (α/Δt²) P_i = −(1/Δt) ⟨∇·u*⟩_i + γ (1/Δt²) (n*_i − n0)/n0      [s-2]

* the right-hand side is the *mixed* source of Tanaka & Masunaga (2010, "Stabilization
  and smoothing of pressure in MPS method by Quasi-Compressibility", J. Comput. Phys.
  229:4279): the velocity divergence of the temporary velocity (which alone gives a
  smooth pressure) plus a small number-density term (γ ≈ 0.01–0.05) that stops the
  density from drifting. γ = 1 with the divergence term dropped is Eq. 7 itself;
* the α P term is the quasi-compressibility of Ikeda et al. (2001) / Tanaka & Masunaga
  (2010): n^{k+1} = n0 (1 + α P) instead of n0, with α [Pa-1] (0.45e-9 for water,
  benchmarks.md). It makes the matrix strictly diagonally dominant and damps the
  high-frequency pressure oscillation the paper mentions.

Derivation of the signs: u^{k+1} = u* − (Δt/ρ)∇P and ∇·u^{k+1} = 0 give
−(1/ρ)∇²P = −(1/Δt)∇·u*; (n^{k+1} − n*)/(Δt n0) = −∇·(u^{k+1} − u*) with n^{k+1} = n0(1+αP)
gives −(1/ρ)∇²P + αP/Δt² = (n* − n0)/(n0 Δt²). A compressed region (n* > n0, ∇·u* < 0)
therefore gets a positive pressure.

Laplacian (Eq. 3) with radius ``re_lap`` (3.1 l0 default) and its own n0, λ. Unknowns are
the FLUID, WALL and SOLID particles that are not on the free surface; free-surface
particles carry a given (Dirichlet) pressure, 0 gauge or e.g. the arc pressure, which is
moved to the right-hand side so the matrix stays symmetric positive definite; DUMMY
particles take no part (their pressure is set to 0 and never used). Assembly is a numba
two-pass CSR build; the solvers are in :mod:`pool.numerics.linear_solvers`, the pressure
gradient of the correction in :mod:`pool.numerics.gradient`.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from .linear_solvers import mdilu_row_diagonal
from .mps import weight
from .particles import DUMMY


@nb.njit(cache=True)
def ppe_source(div, nd, n0, dt, gamma, div_weight):
    """Right-hand side per unit density [s-2]: −c div/Δt + γ (nd − n0)/(n0 Δt²), c = div_weight.

    ``div`` [s-1]: ⟨∇·u*⟩ at the temporary positions; ``nd``: number density n* there.
    Tanaka & Masunaga (2010) mixed source (see the module docstring).
    """
    n = div.shape[0]
    out = np.empty(n)
    for i in range(n):
        out[i] = -div_weight * div[i] / dt + gamma * (nd[i] - n0) / (n0 * dt * dt)
    return out


@nb.njit(cache=True)
def ppe_unknowns(kind, surface, order):
    """Index of each particle in the PPE unknown vector, −1 if not an unknown.

    Unknowns are numbered in the sequence ``order`` (a permutation of the particles, e.g.
    the cell order of the neighbour search), so that the matrix rows follow space: better
    memory locality and a better MILU(0) preconditioner than the particle order, which
    scrambles as the fluid moves.
    """
    n = kind.shape[0]
    idx = np.full(n, -1, dtype=np.int64)
    m = 0
    for k in range(n):
        i = order[k]
        if kind[i] != DUMMY and surface[i] == 0:
            idx[i] = m
            m += 1
    return idx, m


@nb.njit(cache=True)
def csr_row_pointer(pos, indptr, indices, idx, m, re):
    """Row pointer of the CSR matrix coupling the ``m`` unknowns (``idx[i] >= 0``, the row of
    particle i) with their unknown neighbours closer than ``re`` [m], diagonal included: the
    sparsity pattern shared by the PPE and the implicit viscosity."""
    n = pos.shape[0]
    a_ptr = np.zeros(m + 1, dtype=np.int64)
    for i in range(n):
        r = idx[i]
        if r < 0:
            continue
        cnt = 1
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            if idx[j] < 0:
                continue
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            if dx * dx + dy * dy < re * re:
                cnt += 1
        a_ptr[r + 1] = cnt
    for r in range(m):
        a_ptr[r + 1] += a_ptr[r]
    return a_ptr


@nb.njit(cache=True)
def _assemble(pos, kind, surface, p_dirichlet, source, indptr, indices, re, n0, lam, rho,
              alpha, dt, order, split, w_pair, omega):
    """Kernel of :func:`assemble_ppe` and :func:`assemble_ppe_split` (``split``: also
    write the diagonal and the strictly lower and upper parts, else those are empty;
    ``w_pair``: the pair weights w(r_ij; re) aligned with ``indices``, −1 for the pairs
    not closer than re, as :func:`pool.numerics.mps.filtered_density_divergence` gives
    them, or empty: computed here; with ``split`` also the modified D-ILU diagonal of
    ``omega``, row by row as the rows are written in increasing order)."""
    n = pos.shape[0]
    idx, m = ppe_unknowns(kind, surface, order)
    c = 4.0 / (n0 * lam * rho)  # 2 d / (n0 λ ρ), d = 2
    shift = alpha / (dt * dt)
    cap = 0
    for i in range(n):
        if idx[i] >= 0:
            cap += indptr[i + 1] - indptr[i] + 1
    a_ptr = np.zeros(m + 1, dtype=np.int64)
    a_idx = np.empty(cap, dtype=np.int64)
    a_val = np.empty(cap)
    b = np.empty(m)
    scap = cap if split else 0
    diag_out = np.empty(m if split else 0)
    l_ptr = np.zeros(m + 1 if split else 1, dtype=np.int64)
    u_ptr = np.zeros(m + 1 if split else 1, dtype=np.int64)
    l_idx = np.empty(scap, dtype=np.int64)
    l_val = np.empty(scap)
    u_idx = np.empty(scap, dtype=np.int64)
    u_val = np.empty(scap)
    usum = np.empty(m if split else 0)
    d_ilu = np.empty(m if split else 0)
    re2 = re * re
    given = w_pair.shape[0] > 0
    p = 0
    pl = 0
    pu = 0
    for kk in range(n):
        i = order[kk]
        r = idx[i]
        if r < 0:
            continue
        d_at = p
        a_idx[p] = r
        p += 1
        diag = shift
        rhs = source[i]
        su = 0.0
        for k in range(nb.uint64(indptr[i]), nb.uint64(indptr[i + 1])):
            j = nb.uint64(indices[k])
            if kind[j] == DUMMY:
                continue
            if given:
                w = w_pair[k]
                if w < 0.0:
                    continue
            else:
                dx = pos[j, 0] - pos[i, 0]
                dy = pos[j, 1] - pos[i, 1]
                r2 = dx * dx + dy * dy
                if not r2 < re2:  # also false for NaN
                    continue
                w = weight(math.sqrt(r2), re)
            diag += c * w
            col = idx[j]
            if col >= 0:
                v = -c * w
                a_idx[p] = col
                a_val[p] = v
                p += 1
                if split:
                    if col < r:
                        l_idx[pl] = col
                        l_val[pl] = v
                        pl += 1
                    else:
                        u_idx[pu] = col
                        u_val[pu] = v
                        pu += 1
                        su += v
            else:
                rhs += c * w * p_dirichlet[j]
        a_val[d_at] = diag
        b[r] = rhs
        a_ptr[r + 1] = p
        if split:
            diag_out[r] = diag
            l_ptr[r + 1] = pl
            u_ptr[r + 1] = pu
            usum[r] = su
            d_ilu[r] = mdilu_row_diagonal(diag, l_idx, l_val, l_ptr[r], pl, usum, d_ilu,
                                          omega)
    return (idx, a_ptr, a_idx[:p], a_val[:p], b, diag_out, l_ptr, l_idx[:pl], l_val[:pl],
            u_ptr, u_idx[:pu], u_val[:pu], d_ilu)


@nb.njit(cache=True)
def assemble_ppe(pos, kind, surface, p_dirichlet, source, indptr, indices, re, n0, lam,
                 rho, alpha, dt, order):
    """CSR matrix and right-hand side of the PPE (module docstring), SPD.

    Returns ``(idx, a_ptr, a_idx, a_val, b)``; ``idx`` maps particles to unknowns
    (numbered along ``order``, see :func:`ppe_unknowns`).
    Matrix units s-2 Pa-1 (i.e. m kg-1), right-hand side s-2.

    One pass over the neighbour list: the rows are filled in unknown order (particles
    visited along ``order``) into arrays sized by the neighbour-list row lengths (an upper
    bound), so the pair distance and weight are evaluated once per pair (the former
    two-pass build with :func:`csr_row_pointer` evaluated every distance twice).
    Diagonal first in each row, off-diagonals in neighbour-list order.
    """
    out = _assemble(pos, kind, surface, p_dirichlet, source, indptr, indices, re, n0, lam,
                    rho, alpha, dt, order, False, np.empty(0), 0.0)
    return out[0], out[1], out[2], out[3], out[4]


@nb.njit(cache=True)
def assemble_ppe_split(pos, kind, surface, p_dirichlet, source, indptr, indices, re, n0, lam,
                       rho, alpha, dt, order, w_pair, omega):
    """:func:`assemble_ppe` that also returns the split the modified D-ILU solver needs,
    written in the same pass: ``(idx, a_ptr, a_idx, a_val, b, (diag, l_ptr, l_idx, l_val,
    u_ptr, u_idx, u_val))`` with the parts exactly as
    :func:`pool.numerics.linear_solvers.split_strict_triangles` makes them from the CSR
    matrix (same entries, same order), for
    :func:`pool.numerics.linear_solvers.pcg_mdilu_split`. ``w_pair``: the pair weights
    of ``re`` aligned with ``indices`` (−1: not a pair within re) from
    :func:`pool.numerics.mps.filtered_density_divergence`, or an empty array. Also
    returns, last, the modified D-ILU diagonal of ``omega``
    (:func:`pool.numerics.linear_solvers.modified_dilu_diagonal`, bitwise), formed row by
    row in the same pass."""
    out = _assemble(pos, kind, surface, p_dirichlet, source, indptr, indices, re, n0, lam,
                    rho, alpha, dt, order, True, w_pair, omega)
    return (out[0], out[1], out[2], out[3], out[4],
            (out[5], out[6], out[7], out[8], out[9], out[10], out[11]), out[12])


@nb.njit(cache=True)
def gather_unknowns(pressure, idx, m):
    """Warm start: the previous pressure of each unknown."""
    x0 = np.empty(m)
    for i in range(idx.shape[0]):
        if idx[i] >= 0:
            x0[idx[i]] = pressure[i]
    return x0


@nb.njit(cache=True)
def scatter_pressure(x, idx, kind, p_dirichlet, clamp_negative):
    """Full pressure array [Pa]: unknowns from ``x``, surface particles their Dirichlet value,
    dummies 0. ``clamp_negative`` sets negative unknown pressures to 0 (Koshizuka's code)."""
    n = idx.shape[0]
    p = np.zeros(n)
    for i in range(n):
        if idx[i] >= 0:
            v = x[idx[i]]
            if clamp_negative and v < 0.0:
                v = 0.0
            p[i] = v
        elif kind[i] != DUMMY:
            p[i] = p_dirichlet[i]
    return p
