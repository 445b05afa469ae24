"""MPS particle-interaction operators (Koshizuka & Oka 1996; paper Eqs. 2–6).

Every operator is a pure numba function over arrays: positions ``pos`` (N, 2) [m], a CSR
neighbour list ``(indptr, indices)`` from :mod:`pool.numerics.neighbors` built with a radius at
least ``re``, and the operator's effective radius ``re`` [m]. Lattice constants ``n0`` and
``lam`` come from :func:`lattice_constants` for the same ``re``.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

DIM = 2


@nb.njit(cache=True, inline="always")
def weight(r, re):
    """Weight function, paper Eq. 4: w = re/r − 1 for 0 < r < re, else 0 (dimensionless).

    r = 0 (coincident particles) is clipped to a tiny distance so the weight stays finite;
    the collision guard keeps particles apart long before that matters.
    """
    if r >= re:
        return 0.0
    if r < 1e-12 * re:
        r = 1e-12 * re
    return re / r - 1.0


@nb.njit(cache=True, parallel=True)
def number_density(pos, indptr, indices, re):
    """Particle number density n_i = Σ_j w(|r_j − r_i|), paper Eq. 5 (dimensionless)."""
    n = pos.shape[0]
    out = np.zeros(n)
    for i in nb.prange(n):
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            s += weight(math.sqrt(dx * dx + dy * dy), re)
        out[i] = s
    return out


@nb.njit(cache=True, parallel=True)
def scalar_gradient(phi, pos, indptr, indices, re, n0):
    """MPS gradient of a scalar, paper Eq. 2: (d/n0) Σ_j (φ_j − φ_i) r_ij w_ij / |r_ij|².

    Units: [φ] m-1. Returns shape (N, 2).
    """
    n = pos.shape[0]
    out = np.zeros((n, 2))
    for i in nb.prange(n):
        gx = 0.0
        gy = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            r2 = dx * dx + dy * dy
            w = weight(math.sqrt(r2), re)
            if w == 0.0:
                continue
            f = (phi[j] - phi[i]) * w / r2
            gx += f * dx
            gy += f * dy
        out[i, 0] = DIM / n0 * gx
        out[i, 1] = DIM / n0 * gy
    return out


@nb.njit(cache=True, parallel=True)
def scalar_laplacian(phi, pos, indptr, indices, re, n0, lam):
    """MPS Laplacian of a scalar, paper Eq. 3: (2d/(n0 λ)) Σ_j (φ_j − φ_i) w_ij. [φ] m-2."""
    n = pos.shape[0]
    out = np.zeros(n)
    c = 2.0 * DIM / (n0 * lam)
    for i in nb.prange(n):
        s = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            s += (phi[j] - phi[i]) * weight(math.sqrt(dx * dx + dy * dy), re)
        out[i] = c * s
    return out


HEX_SPACING = math.sqrt(2.0 / math.sqrt(3.0))        # a / l0 of the hexagonal lattice
HEX_ROW_SPACING = HEX_SPACING * math.sqrt(3.0) / 2.0  # row spacing / l0
LATTICES = ("square", "hexagonal")


def hexagonal_points(i, j, l0: float, row_offset: float = 0.0):
    """(x, y) [m] of the hexagonal (triangular) lattice of l0² per particle at column
    indices ``i`` and row indices ``j`` (arrays of one shape, raveled on return): spacing
    a = HEX_SPACING l0, rows b = HEX_ROW_SPACING l0 apart, odd rows shifted by a/2;
    y = (j + ``row_offset``) b."""
    x = ((i + 0.5 * (j % 2)) * (HEX_SPACING * l0)).ravel()
    y = ((j + row_offset) * (HEX_ROW_SPACING * l0)).ravel()
    return x, y


def _lattice_distances(re: float, l0: float, dim: int, lattice: str) -> np.ndarray:
    """Distances [m] of the neighbours within ``re`` of a particle inside a perfect lattice in
    which each particle owns the volume l0^dim: "square" (spacing l0) or, in 2-D,
    "hexagonal" (triangular lattice of spacing a = l0 (2/√3)^½ = 1.0746 l0, rows
    (√3/2) a = 0.9306 l0 apart, odd rows shifted by a/2: the same area l0² per particle)."""
    if dim not in (2, 3):
        raise ValueError("dim must be 2 or 3")
    if lattice == "square":
        m = int(math.ceil(re / l0)) + 1
        ax = np.arange(-m, m + 1) * l0
        grids = np.meshgrid(*([ax] * dim), indexing="ij")
        r = np.sqrt(sum(g**2 for g in grids)).ravel()
    elif lattice == "hexagonal" and dim == 2:
        b = HEX_ROW_SPACING * l0
        m = int(math.ceil(re / b)) + 1
        i, j = np.meshgrid(np.arange(-m, m + 1), np.arange(-m, m + 1), indexing="ij")
        x, y = hexagonal_points(i, j, l0)
        r = np.sqrt(x * x + y * y)
    else:
        raise ValueError(f"lattice must be one of {LATTICES} (hexagonal in 2-D only), "
                         f"got {lattice!r}")
    return r[(r > 1e-12 * l0) & (r < re)]


def lattice_constants(re: float, l0: float, dim: int = DIM,
                      lattice: str = "square") -> tuple[float, float]:
    """n0 (Eq. 5) and λ (Eq. 6, in m²) of a particle inside a perfect lattice of l0^dim per
    particle, "square" or (2-D) "hexagonal" (:data:`LATTICES`).

    Computed by direct summation over the lattice, not taken from a table; for the 2-D
    square lattice re = 2.1 l0 gives n0 = 6.540 and λ = 1.388 l0², re = 3.1 l0 gives
    n0 = 18.976 and λ = 2.449 l0² (shared/data/benchmarks.md).
    """
    r = _lattice_distances(re, l0, dim, lattice)
    w = re / r - 1.0
    n0 = float(w.sum())
    lam = float((r**2 * w).sum() / w.sum())
    return n0, lam


@nb.njit(cache=True)
def vector_divergence(u, pos, indptr, indices, re, n0):
    """MPS divergence of a vector field (Koshizuka & Oka 1996, the vector form of Eq. 2):

        ⟨∇·u⟩_i = (d/n0) Σ_j (u_j − u_i)·(r_j − r_i) w_ij / |r_j − r_i|²   [u] m-1.

    Exact for a linear field on a complete square lattice (Σ_j x_ij x_ij w/r² = n0/2).
    Serial (used inside the flow step, which runs one particle set per core).
    """
    n = pos.shape[0]
    out = np.zeros(n)
    for i in range(n):
        s = 0.0
        for k in range(nb.uint64(indptr[i]), nb.uint64(indptr[i + 1])):
            j = nb.uint64(indices[k])
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            r2 = dx * dx + dy * dy
            w = weight(math.sqrt(r2), re)
            if w == 0.0:
                continue
            s += ((u[j, 0] - u[i, 0]) * dx + (u[j, 1] - u[i, 1]) * dy) * w / r2
        out[i] = DIM / n0 * s
    return out


@nb.njit(cache=True)
def number_density_serial(pos, indptr, indices, re):
    """Serial twin of :func:`number_density` (paper Eq. 5), for the one-core flow step."""
    n = pos.shape[0]
    out = np.zeros(n)
    for i in range(n):
        s = 0.0
        for k in range(nb.uint64(indptr[i]), nb.uint64(indptr[i + 1])):
            j = nb.uint64(indices[k])
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            s += weight(math.sqrt(dx * dx + dy * dy), re)
        out[i] = s
    return out


@nb.njit(cache=True)
def filtered_density_divergence(u, pos, indptr, indices, re, n0, with_div, kind, re_lap,
                                skip_kind):
    """One pass over a CSR neighbour list (a Verlet list with pairs beyond ``re``): the
    sub-list of the pairs closer than ``re`` [m] (as
    :func:`pool.numerics.neighbors.filter_neighbors`), the number density on it (as
    :func:`number_density_serial`), if ``with_div`` the divergence of ``u`` on it (as
    :func:`vector_divergence`; else zeros), and the pair weights for the kernels that
    follow at the same positions, each pair's square root taken once:

    * ``w_sub`` (aligned with the sub-list): w(r_ij; ``re``), Eq. 4;
    * ``w_lap`` (aligned with the full list): w(r_ij; ``re_lap``) for the pairs with
      r_ij² < re_lap², −1 for the others (also for a NaN distance) and for every pair of
      a particle of kind ``skip_kind`` (not computed there).

    Each sum is taken over the same pairs in the same order as those functions take it,
    and each weight is computed as :func:`weight` computes it, so the values are bitwise
    theirs. Returns ``(sub_indptr, sub_indices, nd, div, w_sub, w_lap)``.
    """
    n = indptr.shape[0] - 1
    r2max = re * re
    r2lap = re_lap * re_lap
    out_ptr = np.zeros(n + 1, dtype=np.int64)
    out = np.empty(indices.shape[0], dtype=np.int64)
    w_sub = np.empty(indices.shape[0])
    w_lap = np.empty(indices.shape[0])
    nd = np.zeros(n)
    div = np.zeros(n)
    p = 0
    for i in range(n):
        s = 0.0
        sd = 0.0
        xi = pos[i, 0]
        yi = pos[i, 1]
        lap = kind[i] != skip_kind
        for k in range(nb.uint64(indptr[i]), nb.uint64(indptr[i + 1])):
            j = nb.uint64(indices[k])
            dx = pos[j, 0] - xi
            dy = pos[j, 1] - yi
            r2 = dx * dx + dy * dy
            if not (r2 < r2lap and lap):
                w_lap[k] = -1.0
                if not r2 < r2max:
                    continue
            r = math.sqrt(r2)
            if lap and r2 < r2lap:
                w_lap[k] = weight(r, re_lap)
            if r2 < r2max:
                out[p] = j
                w = weight(r, re)
                w_sub[p] = w
                p += 1
                s += w
                if with_div and w != 0.0:
                    sd += ((u[j, 0] - u[i, 0]) * dx + (u[j, 1] - u[i, 1]) * dy) * w / r2
        out_ptr[i + 1] = p
        nd[i] = s
        if with_div:
            div[i] = DIM / n0 * sd
    return out_ptr, out[:p], nd, div, w_sub[:p], w_lap


@nb.njit(cache=True)
def vector_divergence_corrected(u, pos, indptr, indices, re, n0):
    """Divergence of a vector field with the first-order correction matrix of Khayyer &
    Gotoh (2011, "Enhancement of stability and accuracy of the moving particle
    semi-implicit method", J. Comput. Phys. 230:3093) — the matrix the flow step already
    applies to the pressure gradient — instead of the plain vector form of paper Eq. 2:

        ⟨∇u⟩_i = [Σ_j w_ij (u_j − u_i) ⊗ r_ij / |r_ij|²] · M_i⁻¹,
        M_i = Σ_j w_ij r_ij ⊗ r_ij / |r_ij|²,      ⟨∇·u⟩_i = tr ⟨∇u⟩_i     [u] m-1.

    Exact for a linear field on ANY neighbour arrangement; :func:`vector_divergence` is
    exact only where M_i = (n0/d) I (complete regular lattice): on a disordered (e.g.
    sheared) set its relative error is O(anisotropy of M_i), independent of l0, and a pure
    shear u = (y, 0) gets a spurious divergence. Where det M_i < 0.1 (n0/d)² (too few
    neighbours) it falls back to :func:`vector_divergence`'s value. Serial.
    """
    n = pos.shape[0]
    out = np.zeros(n)
    det_min = 0.1 * (n0 / DIM) ** 2
    for i in range(n):
        mxx = 0.0
        mxy = 0.0
        myy = 0.0
        gxx = 0.0
        gxy = 0.0
        gyx = 0.0
        gyy = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            r2 = dx * dx + dy * dy
            w = weight(math.sqrt(r2), re)
            if w == 0.0:
                continue
            f = w / r2
            mxx += f * dx * dx
            mxy += f * dx * dy
            myy += f * dy * dy
            du = u[j, 0] - u[i, 0]
            dv = u[j, 1] - u[i, 1]
            gxx += f * du * dx
            gxy += f * du * dy
            gyx += f * dv * dx
            gyy += f * dv * dy
        det = mxx * myy - mxy * mxy
        if det > det_min:
            out[i] = (gxx * myy - (gxy + gyx) * mxy + gyy * mxx) / det
        else:
            out[i] = DIM / n0 * (gxx + gyy)
    return out
