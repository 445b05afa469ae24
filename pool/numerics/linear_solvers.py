"""Preconditioned conjugate-gradient solvers of the sparse SPD systems (PPE, implicit viscosity).

The matrices are CSR arrays (``a_ptr``, ``a_idx``, ``a_val``) as assembled by
:func:`pool.numerics.ppe.assemble_ppe`. Every solver is a conjugate gradient in numba,
warm-started from ``x0`` and converged when ||b − A x||₂ ≤ rtol ||b||₂ (true residual, every
variant):

* :func:`pcg_mdilu` — modified D-ILU applied by Eisenstat's trick (the flow step's default:
  no factorisation, about half the work per iteration of the others);
* :func:`pcg_milu` — relaxed MILU(0) (~4x fewer iterations than Jacobi on the dam break),
  :func:`pcg_milu_sparse` the same factorisation of a row-sum-lumped sparser copy, and
  :func:`pcg_preconditioned` with factors kept from an earlier step;
* :func:`pcg_jacobi` — diagonal (Jacobi) preconditioning.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np


@nb.njit(cache=True)
def _dot(a, b):
    """Plain serial dot product (np.dot goes to a BLAS that may spawn threads for long
    vectors, which on a shared machine made a 20k-unknown solve 10x slower)."""
    s = 0.0
    for i in range(a.shape[0]):
        s += a[i] * b[i]
    return s


@nb.njit(cache=True)
def _spmv(a_ptr, a_idx, a_val, x, out):
    # indices cast to uint64 (all are >= 0): numba then skips the negative-index
    # wrap-around test on every access, which halves the time of these loops
    m = a_ptr.shape[0] - 1
    for r in range(m):
        s = 0.0
        for p in range(nb.uint64(a_ptr[r]), nb.uint64(a_ptr[r + 1])):
            s += a_val[p] * x[nb.uint64(a_idx[p])]
        out[r] = s


@nb.njit(cache=True)
def pcg_jacobi(a_ptr, a_idx, a_val, b, x0, rtol, maxiter):
    """Jacobi-preconditioned conjugate gradient for an SPD CSR matrix (diagonal stored first).

    Stops when ||b − A x||₂ ≤ rtol ||b||₂ (true residual re-checked at exit).
    Returns ``(x, iterations, relative_residual)``. The Jacobi preconditioner is the
    diagonal-only case of the factorised form that :func:`pcg_preconditioned` applies
    (empty L, U = diag A), so one CG loop serves every preconditioner.
    """
    m = b.shape[0]
    if m == 0:
        return x0.copy(), 0, 0.0
    d_ptr = np.arange(m + 1, dtype=np.int64)
    d_idx = np.arange(m, dtype=np.int64)
    d_val = np.empty(m)
    for r in range(m):
        d_val[r] = a_val[a_ptr[r]]
    return pcg_preconditioned(a_ptr, a_idx, a_val, b, x0, rtol, maxiter, d_ptr, d_idx, d_val,
                              d_idx)


@nb.njit(cache=True)
def _sorted_csr(a_ptr, a_idx, a_val):
    """Copy of a CSR matrix with the column indices of each row sorted ascending."""
    m = a_ptr.shape[0] - 1
    idx = a_idx.copy()
    val = a_val.copy()
    for r in range(m):
        lo = a_ptr[r]
        hi = a_ptr[r + 1]
        for p in range(lo + 1, hi):
            c = idx[p]
            v = val[p]
            q = p - 1
            while q >= lo and idx[q] > c:
                idx[q + 1] = idx[q]
                val[q + 1] = val[q]
                q -= 1
            idx[q + 1] = c
            val[q + 1] = v
    return idx, val


@nb.njit(cache=True)
def milu0(a_ptr, a_idx, a_val, omega):
    """Relaxed modified incomplete factorisation MILU(0) of an SPD M-matrix, M = L U.

    Zero fill (the pattern of A); dropped fill-in is added to the diagonal times ``omega``
    (0: plain IC(0)/ILU(0); 1: MIC(0), row sums kept — Gustafsson 1978; 0.95 is the usual
    robust choice). For symmetric A the factors satisfy U = D Lᵀ, so M is symmetric and a
    valid CG preconditioner. Returns ``(s_idx, f_val, diag_pos)``: the row-sorted pattern,
    the factor values (strictly lower part: L, unit diagonal implied; diagonal and upper
    part: U) and the position of each diagonal entry.
    """
    m = a_ptr.shape[0] - 1
    s_idx, f = _sorted_csr(a_ptr, a_idx, a_val)
    diag_pos = np.empty(m, dtype=np.int64)
    for r in range(m):
        for p in range(a_ptr[r], a_ptr[r + 1]):
            if s_idx[p] == r:
                diag_pos[r] = p
                break
    marker = np.full(m, -1, dtype=np.int64)
    for i in range(m):
        lo = a_ptr[i]
        hi = a_ptr[i + 1]
        for p in range(lo, hi):
            marker[s_idx[p]] = p
        dpi = diag_pos[i]
        for p in range(lo, dpi):  # k < i, ascending
            k = s_idx[p]
            lk = f[p] / f[diag_pos[k]]
            f[p] = lk
            for q in range(diag_pos[k] + 1, a_ptr[k + 1]):  # U_kj, j > k
                j = s_idx[q]
                t = marker[j]
                if t >= 0:
                    f[t] -= lk * f[q]
                else:
                    f[dpi] -= omega * lk * f[q]
        if f[dpi] <= 0.0:
            f[dpi] = a_val[a_ptr[i]] if a_idx[a_ptr[i]] == i else 1.0
        for p in range(lo, hi):
            marker[s_idx[p]] = -1
    return s_idx, f, diag_pos


@nb.njit(cache=True)
def _milu_apply(a_ptr, s_idx, f, diag_pos, r, z):
    """z = (L U)⁻¹ r: forward unit-lower, backward upper."""
    m = r.shape[0]
    for i in range(m):
        s = r[i]
        for p in range(nb.uint64(a_ptr[i]), nb.uint64(diag_pos[i])):
            s -= f[p] * z[nb.uint64(s_idx[p])]
        z[i] = s
    for i in range(m - 1, -1, -1):
        s = z[i]
        for p in range(nb.uint64(diag_pos[i] + 1), nb.uint64(a_ptr[i + 1])):
            s -= f[p] * z[nb.uint64(s_idx[p])]
        z[i] = s / f[diag_pos[i]]


@nb.njit(cache=True)
def pcg_milu(a_ptr, a_idx, a_val, b, x0, rtol, maxiter, omega):
    """Conjugate gradient preconditioned with relaxed MILU(0) (:func:`milu0`) of A itself.

    Same stopping rule and return value as :func:`pcg_jacobi`:
    ||b − A x||₂ ≤ rtol ||b||₂, returns ``(x, iterations, relative_residual)``.
    """
    if b.shape[0] == 0:
        return x0.copy(), 0, 0.0
    s_idx, f, diag_pos = milu0(a_ptr, a_idx, a_val, omega)
    return pcg_preconditioned(a_ptr, a_idx, a_val, b, x0, rtol, maxiter, a_ptr, s_idx, f,
                              diag_pos)


@nb.njit(cache=True)
def sparsify_rowsum(a_ptr, a_idx, a_val, tau):
    """Drop off-diagonal entries with |a_ij| < tau · max_j |a_ij| (row-wise) and add them to
    the diagonal, keeping every row sum (so the constant mode is preserved, as in MIC).

    Used to build a cheaper MILU(0) preconditioner for the re = 3.1 l0 PPE (whose far
    pairs carry small weights): the factorisation visits ~ (nnz per row)² entries.
    Diagonal stays first in each row. An SPD M-matrix stays an SPD M-matrix.
    """
    m = a_ptr.shape[0] - 1
    out_ptr = np.zeros(m + 1, dtype=np.int64)
    out_idx = np.empty(a_idx.shape[0], dtype=np.int64)
    out_val = np.empty(a_val.shape[0])
    p = 0
    for r in range(m):
        lo = a_ptr[r]
        hi = a_ptr[r + 1]
        amax = 0.0
        for q in range(lo + 1, hi):
            v = abs(a_val[q])
            if v > amax:
                amax = v
        d = a_val[lo]
        dpos = p
        out_idx[p] = a_idx[lo]
        p += 1
        for q in range(lo + 1, hi):
            if abs(a_val[q]) >= tau * amax:
                out_idx[p] = a_idx[q]
                out_val[p] = a_val[q]
                p += 1
            else:
                d += a_val[q]
        out_val[dpos] = d
        out_ptr[r + 1] = p
    return out_ptr, out_idx[:p].copy(), out_val[:p].copy()


@nb.njit(cache=True)
def pcg_milu_sparse(a_ptr, a_idx, a_val, b, x0, rtol, maxiter, omega, tau):
    """:func:`pcg_milu` with the MILU(0) factors built from :func:`sparsify_rowsum` (A)."""
    if b.shape[0] == 0:
        return x0.copy(), 0, 0.0
    s_ptr, s_idx0, s_val = sparsify_rowsum(a_ptr, a_idx, a_val, tau)
    s_idx, f, diag_pos = milu0(s_ptr, s_idx0, s_val, omega)
    return pcg_preconditioned(a_ptr, a_idx, a_val, b, x0, rtol, maxiter, s_ptr, s_idx, f,
                              diag_pos)


@nb.njit(cache=True)
def pcg_preconditioned(a_ptr, a_idx, a_val, b, x0, rtol, maxiter, m_ptr, m_idx, m_f,
                       m_diag):
    """CG on A (CSR) with a given MILU(0) factorisation ``(m_ptr, m_idx, m_f, m_diag)``
    from :func:`milu0` of a (possibly older) matrix with the same unknown numbering.

    Any such factorisation is SPD (U = D Lᵀ, D > 0), hence a valid CG preconditioner for
    the current A even after the particles moved a little; only the iteration count
    depends on how close it still is. Same stopping rule and return as :func:`pcg_jacobi`.
    """
    m = b.shape[0]
    x = x0.copy()
    if m == 0:
        return x, 0, 0.0
    bnorm = math.sqrt(_dot(b, b))
    if bnorm == 0.0:
        return np.zeros(m), 0, 0.0
    res = np.empty(m)
    _spmv(a_ptr, a_idx, a_val, x, res)
    for r in range(m):
        res[r] = b[r] - res[r]
    z = np.empty(m)
    _milu_apply(m_ptr, m_idx, m_f, m_diag, res, z)
    d = z.copy()
    rz = _dot(res, z)
    q = np.empty(m)
    tol2 = (rtol * bnorm) ** 2
    it = 0
    rr = _dot(res, res)
    while rr > tol2 and it < maxiter:
        _spmv(a_ptr, a_idx, a_val, d, q)
        dq = _dot(d, q)
        if dq <= 0.0:
            break
        a = rz / dq
        rr = 0.0
        for r in range(m):
            x[r] += a * d[r]
            res[r] -= a * q[r]
            rr += res[r] * res[r]
        _milu_apply(m_ptr, m_idx, m_f, m_diag, res, z)
        rz_new = _dot(res, z)
        beta = rz_new / rz
        rz = rz_new
        for r in range(m):
            d[r] = z[r] + beta * d[r]
        it += 1
    _spmv(a_ptr, a_idx, a_val, x, q)
    rr = 0.0
    for r in range(m):
        rr += (b[r] - q[r]) ** 2
    return x, it, math.sqrt(rr) / bnorm


@nb.njit(cache=True)
def split_strict_triangles(a_ptr, a_idx, a_val):
    """Split a CSR matrix (any column order, diagonal stored first in each row) into its
    diagonal and its strictly lower and strictly upper parts (two CSR matrices).

    Returns ``(diag, l_ptr, l_idx, l_val, u_ptr, u_idx, u_val)``; units those of A.
    """
    m = a_ptr.shape[0] - 1
    nl = 0
    for r in range(m):
        for p in range(a_ptr[r] + 1, a_ptr[r + 1]):
            if a_idx[p] < r:
                nl += 1
    nup = a_idx.shape[0] - m - nl
    l_ptr = np.zeros(m + 1, dtype=np.int64)
    u_ptr = np.zeros(m + 1, dtype=np.int64)
    l_idx = np.empty(nl, dtype=np.int64)
    l_val = np.empty(nl)
    u_idx = np.empty(nup, dtype=np.int64)
    u_val = np.empty(nup)
    diag = np.empty(m)
    pl = 0
    pu = 0
    for r in range(m):
        diag[r] = a_val[a_ptr[r]]
        for p in range(a_ptr[r] + 1, a_ptr[r + 1]):
            c = a_idx[p]
            if c < r:
                l_idx[pl] = c
                l_val[pl] = a_val[p]
                pl += 1
            else:
                u_idx[pu] = c
                u_val[pu] = a_val[p]
                pu += 1
        l_ptr[r + 1] = pl
        u_ptr[r + 1] = pu
    return diag, l_ptr, l_idx, l_val, u_ptr, u_idx, u_val


@nb.njit(cache=True)
def modified_dilu_diagonal(diag, l_ptr, l_idx, l_val, u_ptr, u_val, omega):
    """Diagonal D of the modified D-ILU preconditioner M = (D + L) D⁻¹ (D + U) of a
    symmetric M-matrix A = L + diag(A) + U (Pommerell 1992's D-ILU; "modified": the row
    sums of the dropped part of L D⁻¹ U are added back, Gustafsson 1978, relaxed by
    ``omega``):

        d_i = a_ii − Σ_{k<i} a_ik a_ki / d_k − ω Σ_{k<i} a_ik (s_k − a_ki) / d_k,
        s_k = Σ_{j>k} a_kj,

    using a_ki = a_ik (A symmetric). ω = 1 gives M 1 = A 1. M keeps A's off-diagonal
    entries, so only D is computed (one pass over L, no fill). A d_i that would fall below
    1e-3 a_ii (possible for wide stencils) is reset to a_ii: any D > 0 keeps M SPD.
    """
    m = diag.shape[0]
    s = np.empty(m)
    for k in range(m):
        t = 0.0
        for p in range(u_ptr[k], u_ptr[k + 1]):
            t += u_val[p]
        s[k] = t
    d = np.empty(m)
    for i in range(m):
        d[i] = mdilu_row_diagonal(diag[i], l_idx, l_val, l_ptr[i], l_ptr[i + 1], s, d, omega)
    return d


@nb.njit(cache=True, inline="always")
def mdilu_row_diagonal(diag_i, l_idx, l_val, lo, hi, s, d, omega):
    """d_i of :func:`modified_dilu_diagonal` from row i's strictly lower entries
    ``l_idx/l_val[lo:hi]``, the upper row sums ``s`` and the d_k of the rows before; the
    one formula that function and :func:`pool.numerics.ppe.assemble_ppe_split` (which
    forms D row by row in its pass) share."""
    di = diag_i
    for p in range(nb.uint64(lo), nb.uint64(hi)):
        k = nb.uint64(l_idx[p])
        a = l_val[p]
        di -= (a * a + omega * a * (s[k] - a)) / d[k]
    if not di > 1e-3 * diag_i:
        di = diag_i
    return di


@nb.njit(cache=True)
def _lower_solve(l_ptr, l_idx, l_val, d, v, out):
    """out = (D + L)⁻¹ v (forward substitution)."""
    m = d.shape[0]
    for i in range(m):
        s = v[i]
        for p in range(nb.uint64(l_ptr[i]), nb.uint64(l_ptr[i + 1])):
            s -= l_val[p] * out[nb.uint64(l_idx[p])]
        out[i] = s / d[i]


@nb.njit(cache=True)
def _upper_solve(u_ptr, u_idx, u_val, d, v, out):
    """out = (D + U)⁻¹ v (backward substitution)."""
    m = d.shape[0]
    for i in range(m - 1, -1, -1):
        s = v[i]
        for p in range(nb.uint64(u_ptr[i]), nb.uint64(u_ptr[i + 1])):
            s -= u_val[p] * out[nb.uint64(u_idx[p])]
        out[i] = s / d[i]


@nb.njit(cache=True)
def _true_residual2(a_ptr, a_idx, a_val, b, x, work):
    _spmv(a_ptr, a_idx, a_val, x, work)
    rr = 0.0
    for r in range(b.shape[0]):
        rr += (b[r] - work[r]) ** 2
    return rr


@nb.njit(cache=True)
def pcg_mdilu(a_ptr, a_idx, a_val, b, x0, rtol, maxiter, omega):
    """CG preconditioned with modified D-ILU (:func:`modified_dilu_diagonal`), applied
    with Eisenstat's (1981, "Efficient implementation of a class of preconditioned
    conjugate gradient methods", SIAM J. Sci. Stat. Comput. 2:1) trick.

    With A = (D + L) + (D + U) + K, K = diag(A) − 2D, CG runs on the split-preconditioned
    Â = D^½ (D + L)⁻¹ A (D + U)⁻¹ D^½ (SPD), whose product costs one forward and one
    backward substitution with A's own off-diagonals and no multiplication by A:

        t = (D + U)⁻¹ D^½ v,   Â v = D^½ [t + (D + L)⁻¹ (D^½ v + K t)],

    i.e. about half the work per iteration of CG with separate A-products and MILU(0)
    factors, and no factorisation (D costs one pass over L). Warm start x0; the
    correction is x = x0 + (D + U)⁻¹ D^½ y. Stopping rule as :func:`pcg_jacobi`, on the
    TRUE residual: ||b − A x||₂ ≤ rtol ||b||₂. The true residual is r = (D + L) D^-½ r̂;
    it is evaluated (one A-product) whenever the running estimate ||r̂|| · ratio (ratio
    = ||r||/||r̂|| at the last evaluation) passes the tolerance, and the iteration goes on
    if it does not. Returns ``(x, iterations, relative_residual)``.
    """
    parts = split_strict_triangles(a_ptr, a_idx, a_val)
    return pcg_mdilu_split(a_ptr, a_idx, a_val, b, x0, rtol, maxiter, omega, parts,
                           np.empty(0))


@nb.njit(cache=True)
def pcg_mdilu_split(a_ptr, a_idx, a_val, b, x0, rtol, maxiter, omega, parts, d_given):
    """:func:`pcg_mdilu` with the split of A given: ``parts = (diag, l_ptr, l_idx, l_val,
    u_ptr, u_idx, u_val)`` of :func:`split_strict_triangles` (or of
    :func:`pool.numerics.ppe.assemble_ppe_split`, which writes it in the assembly pass),
    and ``d_given`` the modified D-ILU diagonal of ``omega`` for it
    (:func:`modified_dilu_diagonal`; an empty array: computed here).
    Same iterates, stopping rule and return value."""
    diag, l_ptr, l_idx, l_val, u_ptr, u_idx, u_val = parts
    m = b.shape[0]
    x = x0.copy()
    if m == 0:
        return x, 0, 0.0
    bnorm = math.sqrt(_dot(b, b))
    if bnorm == 0.0:
        return np.zeros(m), 0, 0.0
    tol2 = (rtol * bnorm) ** 2
    work = np.empty(m)
    r0n2 = _true_residual2(a_ptr, a_idx, a_val, b, x, work)
    if r0n2 <= tol2:
        return x, 0, math.sqrt(r0n2) / bnorm
    if d_given.shape[0] == m:
        d = d_given
    else:
        d = modified_dilu_diagonal(diag, l_ptr, l_idx, l_val, u_ptr, u_val, omega)
    sq = np.empty(m)
    kk = np.empty(m)
    for i in range(m):
        sq[i] = math.sqrt(d[i])
        kk[i] = diag[i] - 2.0 * d[i]
    # r̂0 = D^½ (D + L)⁻¹ (b − A x0)
    for r in range(m):
        work[r] = b[r] - work[r]
    rh = np.empty(m)
    _lower_solve(l_ptr, l_idx, l_val, d, work, rh)
    for i in range(m):
        rh[i] *= sq[i]
    rr = _dot(rh, rh)
    ratio2 = r0n2 / rr
    y = np.zeros(m)
    dirn = rh.copy()
    t = np.empty(m)
    w = np.empty(m)
    q = np.empty(m)
    v = np.empty(m)
    it = 0
    beta = 0.0
    while it < maxiter:
        # t = (D + U)⁻¹ D^½ dirn (backward), then w = (D + L)⁻¹ (D^½ dirn + K t) and
        # q = D^½ (t + w) (forward), fused
        # The new direction dirn = r̂ + β dirn of the previous iteration is formed in the
        # same backward pass.
        upd = it > 0
        for i in range(m - 1, -1, -1):
            if upd:
                dirn[i] = rh[i] + beta * dirn[i]
            acc = sq[i] * dirn[i]
            for p in range(nb.uint64(u_ptr[i]), nb.uint64(u_ptr[i + 1])):
                acc -= u_val[p] * t[nb.uint64(u_idx[p])]
            t[i] = acc / d[i]
        dq = 0.0
        for i in range(m):
            acc = sq[i] * dirn[i] + kk[i] * t[i]
            for p in range(nb.uint64(l_ptr[i]), nb.uint64(l_ptr[i + 1])):
                acc -= l_val[p] * w[nb.uint64(l_idx[p])]
            w[i] = acc / d[i]
            q[i] = sq[i] * (t[i] + w[i])
            dq += dirn[i] * q[i]
        if dq <= 0.0:
            break
        a = rr / dq
        rn = 0.0
        for i in range(m):
            y[i] += a * dirn[i]
            rh[i] -= a * q[i]
            rn += rh[i] * rh[i]
        it += 1
        if rn * ratio2 <= tol2:
            for i in range(m):
                v[i] = sq[i] * y[i]
            _upper_solve(u_ptr, u_idx, u_val, d, v, t)
            for i in range(m):
                t[i] += x[i]
            tr = _true_residual2(a_ptr, a_idx, a_val, b, t, work)
            if tr <= tol2:
                return t, it, math.sqrt(tr) / bnorm
            ratio2 = tr / rn if rn > 0.0 else ratio2
        beta = rn / rr
        rr = rn
    for i in range(m):
        v[i] = sq[i] * y[i]
    _upper_solve(u_ptr, u_idx, u_val, d, v, t)
    for i in range(m):
        t[i] += x[i]
    tr = _true_residual2(a_ptr, a_idx, a_val, b, t, work)
    return t, it, math.sqrt(tr) / bnorm
