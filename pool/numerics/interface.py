"""Interface geometry of the continuum surface model: colour, normal, surface delta, curvature.

The continuum surface force (Brackbill, Kothe & Zemach 1992, "A continuum method for
modeling surface tension", J. Comput. Phys. 100:335, Eqs. 13–17) replaces a force on a
sharp surface by a volume force spread over a band of finite thickness,

    f_s = σ κ n̂ δ_s + ∇_s σ δ_s        [N m-3],

where the surface delta δ_s [m-1] has ∫ δ_s dn = 1 across the band, so that ∫ f_s dA over
the band equals the line integral ∮ (σ κ n̂ + ∇_s σ) ds (2-D, per unit depth). On
particles (Morris 2000, "Simulating surface tension with smoothed particle hydrodynamics",
Int. J. Numer. Meth. Fluids 33:333; Adami, Hu & Adams 2010, J. Comput. Phys. 229:5011):

1. **colour** c_i = Σ_j V W(|r_j − r_i|, h) / c_full over the condensed particles j
   (liquid and solid metal, self included), W the 2-D Wendland C2 kernel of support h
   (:func:`wendland_weight`), V = l0² the particle area and c_full the same sum in a full
   square lattice, so c = 1 inside the metal and falls to about 0.5 on the outermost
   particles of a flat surface. There are no gas particles: the colour of the gas is 0 by
   construction, which is what makes the single-phase band one-sided (Eq. 1 of Morris 2000
   with c_gas = 0);
2. **colour gradient** ∇c_i by the first-order corrected difference
   M_i⁻¹ Σ_j V (c_j − c_i) ∇_i W_ij, M_i = Σ_j V (r_j − r_i) ⊗ ∇_i W_ij (Bonet & Lok 1999,
   "Variational and momentum preservation aspects of SPH formulations", Comput. Methods
   Appl. Mech. Engrg. 180:97, Eq. 44), which stays exact for a linear colour even in the
   one-sided neighbourhood of the outermost particles (:func:`corrected_gradient`);
3. **outward normal** n̂ = −∇c/|∇c| and **surface delta** δ_s = |∇c| / D, where D is
   the particle sum Σ l0 |∇c_i| over one column of a flat square-lattice surface
   (:func:`flat_band_integral`): the colour jump the band's particles resolve. With it,
   Σ_i V δ_i over the band of a flat surface is exactly its length; the band is every
   condensed particle with |∇c| l0 ≥ ``band_threshold`` (:data:`BAND_THRESHOLD`; D counts
   the same particles);
4. **curvature** of the surface line through the outermost particles (those with no metal
   in the outward cone of their normal, :func:`outermost_particles`), by a weighted
   least-squares parabola in each band particle's normal frame (a height function,
   :func:`height_function_curvature`), positive where the metal is convex. The colour's
   own divergence ∇·n̂ (Brackbill et al. Eq. 15) is not used: with no gas particles it sees
   a dip where a surface particle is lifted, so its force would push the particle further
   out (docs/model.md, S10).

All kernels are ``@njit(cache=True)`` pure functions over arrays: positions ``pos`` (N, 2)
[m], an int8 mask ``condensed`` (1 for the particles that are metal), a CSR neighbour list
``(indptr, indices)`` built with a radius ≥ h, the kernel support ``h`` [m] and the spacing
``l0`` [m].
"""
from __future__ import annotations

import functools
import math

import numba as nb
import numpy as np

BAND_THRESHOLD = (0.02, 0.06)
"""|∇c| l0 over which a particle enters the interface band (dimensionless): its delta is
tapered smoothly from 0 at the first value to 1 at the second (:func:`band_taper`), so a
particle crossing the band's edge changes its load continuously. On the flat square lattice
with h = 3.1 l0 the band's rows have |∇c| l0 = 0.199, 0.105, 0.030 and the first interior row
0.002; in a lattice jittered by ±0.1 l0 the interior noise reaches 0.03
(tests/test_continuum_surface.py)."""

SUPPORT_FACTOR = 3.1
"""Kernel support h / l0 of the colour (the Laplacian radius of the flow step, so the flow
step's neighbour list covers it)."""


@nb.njit(cache=True, inline="always")
def wendland_weight(r, h):
    """2-D Wendland C2 kernel W(r, h) = 7/(π h²) (1 − q)⁴ (1 + 4q), q = r/h < 1 [m-2]
    (Wendland 1995; ∫ W dA = 1)."""
    q = r / h
    if q >= 1.0:
        return 0.0
    a = 1.0 - q
    return 7.0 / (math.pi * h * h) * a * a * a * a * (1.0 + 4.0 * q)


@nb.njit(cache=True, inline="always")
def wendland_slope(r, h):
    """dW/dr of :func:`wendland_weight` [m-3]: −140/(π h³) q (1 − q)³."""
    q = r / h
    if q >= 1.0:
        return 0.0
    a = 1.0 - q
    return -140.0 / (math.pi * h * h * h) * q * a * a * a


@functools.lru_cache(maxsize=None)
def full_colour_sum(h: float, l0: float) -> float:
    """Σ_j l0² W(|r_j|, h) over a complete square lattice of spacing l0, self included
    (dimensionless; 1 + O((l0/h)⁴)): the colour normaliser c_full."""
    m = int(math.ceil(h / l0)) + 1
    s = 0.0
    for a in range(-m, m + 1):
        for b in range(-m, m + 1):
            r = math.hypot(a * l0, b * l0)
            if r < h:
                s += l0 * l0 * float(wendland_weight(r, h))
    return s


@nb.njit(cache=True)
def colour(pos, condensed, indptr, indices, h, vol, c_full):
    """Smoothed colour c_i = Σ_j V W_ij / c_full over condensed j, self included (step 1 of
    the module docstring; dimensionless, 0 at particles that are not condensed)."""
    n = pos.shape[0]
    c = np.zeros(n)
    w0 = wendland_weight(0.0, h)
    for i in range(n):
        if condensed[i] == 0:
            continue
        s = w0
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            if j == i or condensed[j] == 0:
                continue
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            s += wendland_weight(math.sqrt(dx * dx + dy * dy), h)
        c[i] = vol * s / c_full
    return c


@nb.njit(cache=True)
def corrected_gradient(c, pos, condensed, indptr, indices, h, vol):
    """Corrected gradient ∇c_i = M_i⁻ᵀ Σ_j V (c_j − c_i) ∇_i W_ij of a field c over condensed j
    (step 2 of the module docstring; the colour, or σ for the Marangoni stress) [c m-1],
    (N, 2); 0 at particles that are not condensed. M_i = Σ_j V (r_j − r_i) ⊗ ∇_i W_ij is
    the Bonet–Lok correction over the same neighbours, replaced by the identity where it is
    nearly singular (det M < 0.05)."""
    n = pos.shape[0]
    out = np.zeros((n, 2))
    for i in range(n):
        if condensed[i] == 0:
            continue
        m00 = m01 = m10 = m11 = 0.0
        sx = 0.0
        sy = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            if j == i or condensed[j] == 0:
                continue
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            r = math.sqrt(dx * dx + dy * dy)
            if r <= 0.0 or r >= h:
                continue
            # ∇_i W_ij = W'(r) (r_i − r_j)/r
            g = wendland_slope(r, h) / r
            gx = -vol * g * dx
            gy = -vol * g * dy
            m00 += dx * gx
            m01 += dx * gy
            m10 += dy * gx
            m11 += dy * gy
            dc = c[j] - c[i]
            sx += dc * gx
            sy += dc * gy
        det = m00 * m11 - m01 * m10
        if det < 0.05:
            a00, a01, a10, a11 = 1.0, 0.0, 0.0, 1.0
        else:
            a00, a01, a10, a11 = m11 / det, -m01 / det, -m10 / det, m00 / det
        # Σ_j V (c_j − c_i) ∇W_ij = Mᵀ ∇c  →  ∇c = M⁻ᵀ s
        out[i, 0] = a00 * sx + a10 * sy
        out[i, 1] = a01 * sx + a11 * sy
    return out


@nb.njit(cache=True, inline="always")
def band_taper(g_l0, lo, hi):
    """Smooth step 0 → 1 of the band membership over lo ≤ |∇c| l0 ≤ hi (cubic Hermite)."""
    if g_l0 <= lo:
        return 0.0
    if g_l0 >= hi:
        return 1.0
    s = (g_l0 - lo) / (hi - lo)
    return s * s * (3.0 - 2.0 * s)


OUTER_GRADIENT = 0.1
"""|∇c| l0 at or above which a particle is certainly at the surface (dimensionless): the
outermost two rows of a flat square lattice have 0.199 and 0.105, interior noise of a
lattice jittered by ±0.2 l0 stays below 0.07. The band is restricted to particles within the
kernel support of such a particle, so interior noise far from the surface is never loaded."""


@nb.njit(cache=True)
def near_surface(grad_c, condensed, pos, indptr, indices, l0, radius):
    """1 for condensed particles within ``radius`` [m] of a condensed particle with
    |∇c| l0 ≥ :data:`OUTER_GRADIENT` (itself included), else 0 (int8)."""
    n = pos.shape[0]
    outer = np.zeros(n, dtype=np.int8)
    for i in range(n):
        if condensed[i] != 0:
            if math.sqrt(grad_c[i, 0] ** 2 + grad_c[i, 1] ** 2) * l0 >= OUTER_GRADIENT:
                outer[i] = 1
    near = outer.copy()
    r2 = radius * radius
    for i in range(n):
        if condensed[i] == 0 or near[i] != 0:
            continue
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            if outer[j] == 0:
                continue
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            if dx * dx + dy * dy < r2:
                near[i] = 1
                break
    return near


@nb.njit(cache=True)
def normal_and_delta(grad_c, condensed, l0, d_flat, lo, hi):
    """Outward unit normal n̂ = −∇c/|∇c| and surface delta δ_s = taper |∇c| / D [m-1] on
    the band (|∇c| l0 > lo; the taper of :func:`band_taper`; step 3 of the module
    docstring). Returns (normal (N, 2), delta (N,), band int8 (N,)); zero off the band."""
    n = grad_c.shape[0]
    normal = np.zeros((n, 2))
    delta = np.zeros(n)
    band = np.zeros(n, dtype=np.int8)
    for i in range(n):
        if condensed[i] == 0:
            continue
        g = math.sqrt(grad_c[i, 0] ** 2 + grad_c[i, 1] ** 2)
        w = band_taper(g * l0, lo, hi)
        if w == 0.0:
            continue
        band[i] = 1
        normal[i, 0] = -grad_c[i, 0] / g
        normal[i, 1] = -grad_c[i, 1] / g
        delta[i] = w * g / d_flat
    return normal, delta, band


@nb.njit(cache=True, inline="always")
def outward_cone_empty(i, pos, blocks, indptr, indices, ox, oy, radius, cos_half):
    """True if no neighbour j of particle i with ``blocks[j] != 0`` lies within ``radius``
    [m] inside the cone of half-angle arccos(``cos_half``) around the unit direction
    (ox, oy): the geometric outermost test, shared with the paper model's
    (:func:`pool.physics.surface_tension.outermost_surface`)."""
    for k in range(indptr[i], indptr[i + 1]):
        j = indices[k]
        if j == i or blocks[j] == 0:
            continue
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        r = math.sqrt(dx * dx + dy * dy)
        if r >= radius or r == 0.0:
            continue
        if dx * ox + dy * oy > cos_half * r:
            return False
    return True


@nb.njit(cache=True)
def outermost_particles(pos, condensed, normal, band, indptr, indices, radius, cos_half):
    """1 for band particles with no condensed neighbour within ``radius`` [m] inside the
    outward cone of half-angle arccos(``cos_half``) around n̂_i: the particles that carry the
    surface line of :func:`height_function_curvature` (int8)."""
    n = pos.shape[0]
    out = np.zeros(n, dtype=np.int8)
    for i in range(n):
        if band[i] != 0 and outward_cone_empty(i, pos, condensed, indptr, indices,
                                               normal[i, 0], normal[i, 1], radius, cos_half):
            out[i] = 1
    return out


@nb.njit(cache=True)
def height_function_curvature(pos, normal, band, outer, indptr, indices, h, l0):
    """Curvature κ_i [m-1] of the surface above each band particle, positive where the metal
    is convex: in the frame of n̂_i (tangent t̂ = (−n_y, n_x)) the outermost particles j
    within h give points (s_j, η_j) = ((r_j − r_i)·t̂, (r_j − r_i)·n̂); a weighted
    least-squares parabola η = a + b s + c s² (weights W(|s_j|, h)) gives the curvature of
    the line through the outermost particles' centres, −2c/(1 + b²)^{3/2} (the height-function
    curvature of Cummins, Francois & Kothe 2005, J. Comput. Phys. 203:225, Eq. 8, on particle
    points), and the surface half a spacing further out (the cell the outermost particle
    owns) has κ/(1 + κ l0/2). 0 where fewer than three points span at least 2 l0, or off the
    band. A surface particle lifted above its neighbours sees a convex parabola and is pulled
    back; the colour's own ∇·n̂ sees a dip there (docs/model.md)."""
    n = pos.shape[0]
    kappa = np.zeros(n)
    for i in range(n):
        if band[i] == 0:
            continue
        nx = normal[i, 0]
        ny = normal[i, 1]
        tx = -ny
        ty = nx
        # normal equations of the weighted fit in (1, s, s²)
        m00 = m01 = m02 = m11 = m12 = m22 = 0.0
        b0 = b1 = b2 = 0.0
        npts = 0
        smin = 1e300
        smax = -1e300
        for k in range(indptr[i], indptr[i + 1] + 1):
            if k == indptr[i + 1]:
                j = i                       # the particle itself, if outermost
            else:
                j = indices[k]
                if j == i:
                    continue
            if outer[j] == 0:
                continue
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            sj = dx * tx + dy * ty
            ej = dx * nx + dy * ny
            w = wendland_weight(abs(sj), h)
            if w <= 0.0 or dx * dx + dy * dy >= h * h:
                continue
            npts += 1
            smin = min(smin, sj)
            smax = max(smax, sj)
            s2 = sj * sj
            m00 += w
            m01 += w * sj
            m02 += w * s2
            m11 += w * s2
            m12 += w * s2 * sj
            m22 += w * s2 * s2
            b0 += w * ej
            b1 += w * ej * sj
            b2 += w * ej * s2
        if npts < 3 or smax - smin < 2.0 * l0:
            continue
        # solve the symmetric 3x3 system by Cramer's rule
        det = (m00 * (m11 * m22 - m12 * m12) - m01 * (m01 * m22 - m12 * m02)
               + m02 * (m01 * m12 - m11 * m02))
        if abs(det) <= 1e-12 * (m00 * m11 * m22 + 1e-300):
            continue
        db = (m00 * (b1 * m22 - m12 * b2) - b0 * (m01 * m22 - m12 * m02)
              + m02 * (m01 * b2 - b1 * m02))
        dc = (m00 * (m11 * b2 - b1 * m12) - m01 * (m01 * b2 - b1 * m02)
              + b0 * (m01 * m12 - m11 * m02))
        b = db / det
        c = dc / det
        k_line = -2.0 * c / (1.0 + b * b) ** 1.5
        den = 1.0 + 0.5 * l0 * k_line
        if den < 0.5:
            den = 0.5
        kappa[i] = k_line / den
    return kappa


def interface_fields(pos, condensed, indptr, indices, l0, d_flat=None,
                     support_factor=SUPPORT_FACTOR, band_threshold=BAND_THRESHOLD):
    """Colour, outward normal, surface delta [m-1], band mask and curvature [m-1] of the
    condensed particles (steps 1–4 of the module docstring), as a dict. ``d_flat``: the band
    integral D [m-1 · m]; None takes :func:`flat_band_integral` for this support."""
    h = support_factor * l0
    vol = l0 * l0
    if d_flat is None:
        d_flat = flat_band_integral(support_factor, band_threshold)
    condensed = np.ascontiguousarray(condensed, dtype=np.int8)
    c = colour(pos, condensed, indptr, indices, h, vol, full_colour_sum(h, l0))
    gc = corrected_gradient(c, pos, condensed, indptr, indices, h, vol)
    near = near_surface(gc, condensed, pos, indptr, indices, l0, h)
    normal, delta, band = normal_and_delta(gc, near, l0, d_flat, band_threshold[0],
                                           band_threshold[1])
    outer = outermost_particles(pos, condensed, normal, band, indptr, indices, 2.1 * l0,
                                math.cos(math.pi / 4))
    kappa = height_function_curvature(pos, normal, band, outer, indptr, indices, h, l0)
    return {"colour": c, "grad_colour": gc, "normal": normal, "delta": delta, "band": band,
            "curvature": kappa, "outer": outer}


@functools.lru_cache(maxsize=None)
def flat_band_integral(support_factor: float = SUPPORT_FACTOR,
                       band_threshold: float = BAND_THRESHOLD) -> float:
    """D = Σ_i l0 |∇c_i| over the band particles of one column under a flat surface of the
    cell-centred square lattice (dimensionless: the colour jump the band resolves; module
    docstring, step 3). Computed on a patch wide enough that its centre column is a column of
    an infinite flat surface; independent of l0."""
    from .neighbors import neighbor_list_serial

    l0 = 1.0
    m = int(math.ceil(support_factor)) + 2
    nx, ny = 4 * m + 1, 3 * m
    ii, jj = np.meshgrid(np.arange(nx), np.arange(ny), indexing="xy")
    pos = np.column_stack([(ii.ravel() - 2 * m) * l0, -(jj.ravel() + 0.5) * l0]).astype(np.float64)
    # side and bottom edges of the patch are far from the centre column's band
    h = support_factor * l0
    ip, ix = neighbor_list_serial(pos, h)
    cond = np.ones(pos.shape[0], dtype=np.int8)
    c = colour(pos, cond, ip, ix, h, l0 * l0, full_colour_sum(h, l0))
    gc = corrected_gradient(c, pos, cond, ip, ix, h, l0 * l0)
    _, delta, _ = normal_and_delta(gc, cond, l0, 1.0, band_threshold[0], band_threshold[1])
    centre = (np.abs(pos[:, 0]) < 0.5 * l0) & (pos[:, 1] > -(ny - m) * l0)
    return float(np.sum(l0 * delta[centre]))
