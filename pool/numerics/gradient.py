"""Pressure gradient of the MPS correction step (paper Eq. 2, Koshizuka & Oka 1996).

Default :func:`pressure_gradient_corrected` (minimum pressure plus the Khayyer & Gotoh 2011
first-order correction matrix, needed for a calm tank at rest); the plain form (Eq. 2 with
the minimum-pressure correction of Koshizuka & Oka 1996):

    ⟨∇P⟩_i = (d/n0) Σ_j (P_j − P̂_i) r_ij w_ij / |r_ij|²,  P̂_i = min(P_i, min_j P_j),

which is purely repulsive and hence free of the tensile instability. It is not pairwise
antisymmetric; :func:`pressure_gradient_symmetric` is the momentum-conserving alternative
(pair force ∝ (P_i + P_j − 2 P_floor) r_ij w_ij / |r_ij|², P_floor = the lowest pressure
in the set), which is exact for linear fields only in a complete neighbourhood.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from .mps import weight
from .particles import DUMMY, FLUID


@nb.njit(cache=True, inline="always")
def local_minimum_pressure(i, pressure, pos, kind, indptr, indices, re2):
    """P̂_i = min(P_i, min_j P_j) over the non-DUMMY neighbours j closer than sqrt(re2) [Pa]
    (the minimum pressure of Koshizuka & Oka 1996's stable gradient)."""
    pmin = pressure[i]
    for k in range(nb.uint64(indptr[i]), nb.uint64(indptr[i + 1])):
        j = nb.uint64(indices[k])
        if kind[j] == DUMMY:
            continue
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        if dx * dx + dy * dy < re2 and pressure[j] < pmin:
            pmin = pressure[j]
    return pmin


@nb.njit(cache=True)
def pressure_gradient_min(pressure, pos, kind, indptr, indices, re, n0):
    """⟨∇P⟩_i [Pa m-1] with the minimum-pressure correction (Koshizuka & Oka 1996, Eq. 2
    with P_i replaced by P̂_i), for FLUID particles (zero elsewhere). DUMMY neighbours are
    skipped (their pressure is not solved)."""
    n = pos.shape[0]
    g = np.zeros((n, 2))
    re2 = re * re
    for i in range(n):
        if kind[i] != FLUID:
            continue
        pmin = local_minimum_pressure(i, pressure, pos, kind, indptr, indices, re2)
        gx = 0.0
        gy = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            if kind[j] == DUMMY:
                continue
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            r2 = dx * dx + dy * dy
            w = weight(math.sqrt(r2), re)
            if w == 0.0:
                continue
            f = (pressure[j] - pmin) * w / r2
            gx += f * dx
            gy += f * dy
        g[i, 0] = 2.0 / n0 * gx
        g[i, 1] = 2.0 / n0 * gy
    return g


@nb.njit(cache=True)
def pressure_gradient_symmetric(pressure, pos, kind, indptr, indices, re, n0):
    """Momentum-conserving pressure gradient [Pa m-1] for FLUID particles:

        ⟨∇P⟩_i = (d/n0) Σ_j (P_i + P_j − 2 P_floor) r_ij w_ij / |r_ij|²,

    P_floor = min over non-dummy particles. The pair terms are antisymmetric, so the
    fluid–fluid pressure forces sum to zero exactly (equal particle masses). In a complete
    neighbourhood Σ_j r_ij w_ij/|r_ij|² = 0 and this equals Eq. 2; at a free surface it adds
    a repulsion (P_i − P_floor) Σ_j r_ij w/r², the price of exact conservation.
    """
    n = pos.shape[0]
    g = np.zeros((n, 2))
    pf = np.inf
    for i in range(n):
        if kind[i] != DUMMY and pressure[i] < pf:
            pf = pressure[i]
    for i in range(n):
        if kind[i] != FLUID:
            continue
        gx = 0.0
        gy = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            if kind[j] == DUMMY:
                continue
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            r2 = dx * dx + dy * dy
            w = weight(math.sqrt(r2), re)
            if w == 0.0:
                continue
            f = (pressure[i] + pressure[j] - 2.0 * pf) * w / r2
            gx += f * dx
            gy += f * dy
        g[i, 0] = 2.0 / n0 * gx
        g[i, 1] = 2.0 / n0 * gy
    return g


@nb.njit(cache=True, inline="always")
def _gradient_corrected_row(i, pressure, pos, kind, indptr, indices, re, n0, det_min,
                            w_pair, given, re2):
    """⟨∇P⟩_i of :func:`_gradient_corrected` (both components)."""
    pmin = local_minimum_pressure(i, pressure, pos, kind, indptr, indices, re2)
    gx = 0.0
    gy = 0.0
    cxx = 0.0
    cxy = 0.0
    cyy = 0.0
    for k in range(nb.uint64(indptr[i]), nb.uint64(indptr[i + 1])):
        j = nb.uint64(indices[k])
        if kind[j] == DUMMY:
            continue
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        r2 = dx * dx + dy * dy
        if r2 >= re2:
            continue
        if given:
            w = w_pair[k] if r2 > 0.0 else 0.0
        else:
            w = re / math.sqrt(r2) - 1.0 if r2 > 0.0 else 0.0
        if w == 0.0:
            continue
        wr = w / r2                  # one division per pair for the four sums
        f = (pressure[j] - pmin) * wr
        gx += f * dx
        gy += f * dy
        cxx += wr * dx * dx
        cxy += wr * dx * dy
        cyy += wr * dy * dy
    s = 2.0 / n0
    gx *= s
    gy *= s
    cxx *= s
    cxy *= s
    cyy *= s
    det = cxx * cyy - cxy * cxy
    if det > det_min:
        return (cyy * gx - cxy * gy) / det, (-cxy * gx + cxx * gy) / det
    return gx, gy


@nb.njit(cache=True)
def _gradient_corrected(pressure, pos, kind, indptr, indices, re, n0, det_min, w_pair):
    """Minimum-pressure gradient with the first-order correction matrix [Pa m-1], FLUID only.

    Khayyer & Gotoh (2011, "Enhancement of stability and accuracy of the moving particle
    semi-implicit method", J. Comput. Phys. 230:3093), corrective matrix form:

        ⟨∇P⟩_i = C_i⁻¹ (d/n0) Σ_j (P_j − P̂_i) r_ij w_ij / |r_ij|²,
        C_i = (d/n0) Σ_j w_ij r_ij ⊗ r_ij / |r_ij|²,

    with P̂_i the minimum pressure of :func:`pressure_gradient_min`. C_i = I in a complete
    square lattice (so this is Eq. 2 there) and C_i⁻¹ restores exactness for linear fields
    at the free surface, where Eq. 2 supports a surface particle with only about half of
    the hydrostatic gradient (which lets the top layer sink into the one below: a short-wave
    surface instability in a tank at rest). Where det C_i < ``det_min`` (a nearly isolated
    particle) the uncorrected Eq. 2 is used. DUMMY neighbours are skipped.
    ``w_pair``: the weights w(r_ij; re) aligned with ``indices`` (from
    :func:`pool.numerics.mps.filtered_density_divergence` on the same list and positions),
    or empty: computed here.
    """
    given = w_pair.shape[0] > 0
    n = pos.shape[0]
    g = np.zeros((n, 2))
    re2 = re * re
    for i in range(n):
        if kind[i] != FLUID:
            continue
        g[i, 0], g[i, 1] = _gradient_corrected_row(i, pressure, pos, kind, indptr, indices,
                                                   re, n0, det_min, w_pair, given, re2)
    return g


@nb.njit(cache=True)
def pressure_gradient_corrected(pressure, pos, kind, indptr, indices, re, n0, det_min):
    """Minimum-pressure gradient with the first-order correction matrix [Pa m-1], FLUID only
    (Khayyer & Gotoh 2011; formula, fallback and units in :func:`_gradient_corrected`)."""
    return _gradient_corrected(pressure, pos, kind, indptr, indices, re, n0, det_min,
                               np.empty(0))


@nb.njit(cache=True)
def pressure_gradient_corrected_w(pressure, pos, kind, indptr, indices, re, n0, det_min,
                                  w_pair):
    """:func:`pressure_gradient_corrected` with the pair weights of ``re`` given, aligned
    with ``indices`` (:func:`pool.numerics.mps.filtered_density_divergence`)."""
    return _gradient_corrected(pressure, pos, kind, indptr, indices, re, n0, det_min, w_pair)


@nb.njit(cache=True, parallel=True)
def pressure_gradient_corrected_w_parallel(pressure, pos, kind, indptr, indices, re, n0,
                                           det_min, w_pair):
    """:func:`pressure_gradient_corrected_w` over numba's threads (gather: bitwise the
    serial result)."""
    n = pos.shape[0]
    g = np.zeros((n, 2))
    re2 = re * re
    given = w_pair.shape[0] > 0
    for i in nb.prange(n):
        if kind[i] != FLUID:
            continue
        gx, gy = _gradient_corrected_row(i, pressure, pos, kind, indptr, indices, re, n0,
                                         det_min, w_pair, given, re2)
        g[i, 0] = gx
        g[i, 1] = gy
    return g
