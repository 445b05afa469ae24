"""Free-surface detection for the pressure Poisson equation.

Two detectors (``method`` of :func:`detect_free_surface`, ``FlowParams.surface_detector``):
"asymmetry" (the default) and "sector". Both take a FLUID particle as a candidate only if
``n_i < beta · n0`` (number density, Koshizuka & Oka 1996; ``beta = 0.97``,
shared/data/benchmarks.md): a compressed particle must stay in the pressure solve, the only
thing that pushes its neighbours apart. They differ in the geometric test of the candidates.

``"sector"``: a candidate is on the free surface if some sector of opening ``min_sector``
(100°) with its apex at the particle contains none of its neighbours within ``re``, i.e. if
the largest angular gap between the directions to its neighbours is at least
``min_sector`` (:func:`largest_empty_sector`). This is the neighbour-free cone ("scan
region", half-angle π/4 around the estimated normal) of Marrone, Colagrossi, Le Touzé &
Graziani 2010, "Fast free-surface detection and level-set function definition in SPH
solvers", J. Comput. Phys. 229:3652, with the cone's axis taken as the most open direction
instead of an estimated normal, so an error of the normal cannot hide a surface particle.
On a flat surface the empty sector is 180°, at a convex corner more; an interior particle's
neighbours leave gaps of 30–60° on a lattice. Letting the axis turn freely finds more
empty sectors in the interior than one fixed axis does, so the opening is wider than the
paper's 90°: on jittered interior blocks (every particle moved by up to 0.3 l0) the
largest gap reached 91.8° in 5.8e5 particles, with 47 at 85° or more and 457 at 80° or
more (benchmarks/free_surface_study.py), a tail falling about tenfold per 5°. A particle
at the bottom of a notch narrower than ``min_sector`` (a concave corner of the surface, or
between the surface and a wall) is not flagged. On disordered samples the sector test
flags no interior particle where the asymmetry test flags up to 21 per sample, and misses
few surface particles besides the compressed ones (docs/model.md, N4). It is not the
default: with it the receding 90° wall drop (pool.validation.contact_angle, 30 × 15, 60
capillary times) settles at 82.5° instead of 87.8° (target 90 ± 5°). Without the density
gate (every exposed particle Dirichlet, compressed ones too) the wall drops diverged and
the Laplace drop's surface force fell from 62 to 29 Pa.

``"asymmetry"``: the candidate's neighbour distribution (after Khayyer, Gotoh & Shao 2009,
"Enhanced predictions of wave impact pressure by improved incompressible SPH methods",
Appl. Ocean Res. 31:111, and the asymmetry indicators used in MPS since): the normalised
unit-vector sum

    F_i = (d / n0) Σ_j w_ij (r_j − r_i) / |r_j − r_i|

vanishes for a particle with a complete, symmetric neighbourhood and is of order 0.5–1 for
a particle on a flat surface. A candidate is on the surface only if ``|F_i| ≥ f_min``, or
if its density is so low (``n_i < beta_low · n0``) that it is a splash/isolated particle
anyway. This stops interior particles whose number density dips below 0.97 n0 (transient
rarefaction in the dam-break front or under a falling jet) from being given a Dirichlet
pressure, which would punch a pressure hole into the fluid; in a disordered interior,
though, |F_i| > 0.35 and n_i < 0.8 n0 occur too.

Both detectors treat the other kinds alike. The geometric test (sector or |F|) is applied
to FLUID particles only: WALL and SOLID particles are flagged by the density criterion
``n_i < beta n0`` alone (as in Koshizuka's code), since their neighbourhood is asymmetric
by construction (dummies behind, fluid in front), so the test says nothing about a free
surface there; a wall particle at the water line must be Dirichlet, or its solved pressure
pushes the fluid corner particle inwards. With ``walls = 0`` WALL particles are never
flagged.

The weights use the number-density radius ``re``; DUMMY particles count in n_i and F_i
and block sectors (they complete the neighbourhood of wall particles and of fluid next to
a wall) but are never themselves flagged (they are not in the PPE).
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from .mps import weight
from .particles import DUMMY, FLUID, WALL


@nb.njit(cache=True, inline="always")
def _direction_sum(i, pos, indptr, indices, re, walls_of):
    """Σ_j w_ij r_ij/|r_ij| and Σ_j w_ij over the neighbours j of i: all of them
    (``walls_of`` None; numba compiles the test away) or the WALL/DUMMY ones of the kinds
    ``walls_of``."""
    fx = 0.0
    fy = 0.0
    s = 0.0
    for k in range(indptr[i], indptr[i + 1]):
        j = indices[k]
        if walls_of is not None:
            if walls_of[j] != WALL and walls_of[j] != DUMMY:
                continue
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        r = math.sqrt(dx * dx + dy * dy)
        w = weight(r, re)
        if w == 0.0:
            continue
        s += w
        fx += w * dx / r
        fy += w * dy / r
    return fx, fy, s


@nb.njit(cache=True, inline="always")
def weighted_direction_sum(i, pos, indptr, indices, re):
    """Σ_j w_ij r_ij/|r_ij| of particle i (dimensionless, 2 components): zero for a full,
    symmetric neighbourhood, pointing into the fluid at a surface; and Σ_j w_ij, the number
    density n_i of Eq. 5, from the same pass. Returns ``(fx, fy, n_i)``."""
    return _direction_sum(i, pos, indptr, indices, re, None)


@nb.njit(cache=True, inline="always")
def wall_direction_sum(i, pos, kind, indptr, indices, re):
    """:func:`weighted_direction_sum` over the WALL and DUMMY neighbours of i only: points
    from i towards the wall (the wall normal into the liquid is minus its direction)."""
    return _direction_sum(i, pos, indptr, indices, re, kind)


@nb.njit(cache=True)
def neighbor_asymmetry(pos, indptr, indices, re, n0):
    """|F_i| = |(d/n0) Σ_j w_ij r_ij/|r_ij|| (dimensionless), see the module docstring."""
    n = pos.shape[0]
    out = np.zeros(n)
    for i in range(n):
        fx, fy, _ = weighted_direction_sum(i, pos, indptr, indices, re)
        out[i] = 2.0 / n0 * math.sqrt(fx * fx + fy * fy)
    return out


MIN_SECTOR = math.radians(100.0)   # rad, opening of the empty sector (module docstring)
SURFACE_DETECTORS = ("sector", "asymmetry")


@nb.njit(cache=True, inline="always")
def _sector_of(i, pos, indptr, indices, re, ang):
    """Largest empty sector [rad] of particle i (:func:`largest_empty_sector`); ``ang`` a
    scratch array of at least i's neighbour count."""
    m = 0
    for k in range(indptr[i], indptr[i + 1]):
        j = indices[k]
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        r2 = dx * dx + dy * dy
        if r2 >= re * re or r2 == 0.0:
            continue
        t = math.atan2(dy, dx)
        q = m                                        # insertion sort, ascending
        while q > 0 and ang[q - 1] > t:
            ang[q] = ang[q - 1]
            q -= 1
        ang[q] = t
        m += 1
    if m == 0:
        return 2.0 * math.pi
    gap = ang[0] + 2.0 * math.pi - ang[m - 1]
    for q in range(1, m):
        gap = max(gap, ang[q] - ang[q - 1])
    return gap


_OCT_C = math.cos(math.pi / 8.0)
_OCT_S = math.sin(math.pi / 8.0)


@nb.njit(cache=True, inline="always")
def _all_octants_taken(i, pos, indptr, indices, re):
    """True if each of eight 45° octants around particle i holds a neighbour within re: then
    no empty sector is wider than 90°, since an open arc wider than 90° contains a whole
    octant (a direction on an octant's edge may count for either side). The octants are
    turned by 22.5° so that the lattice directions (multiples of 45° and 30°) fall inside
    them, not on their edges."""
    mask = 0
    for k in range(indptr[i], indptr[i + 1]):
        j = indices[k]
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        r2 = dx * dx + dy * dy
        if r2 >= re * re or r2 == 0.0:
            continue
        u = _OCT_C * dx + _OCT_S * dy                 # direction turned by −22.5°
        v = _OCT_C * dy - _OCT_S * dx
        if v >= 0.0:
            if u >= 0.0:
                o = 0 if u > v else 1
            else:
                o = 2 if -u < v else 3
        elif u < 0.0:
            o = 4 if -u > -v else 5
        else:
            o = 6 if u < -v else 7
        mask |= 1 << o
        if mask == 255:
            return True
    return False


@nb.njit(cache=True)
def _max_degree(indptr):
    deg = 0
    for i in range(indptr.shape[0] - 1):
        deg = max(deg, indptr[i + 1] - indptr[i])
    return deg


@nb.njit(cache=True)
def largest_empty_sector(pos, indptr, indices, re):
    """Opening [rad] of the largest sector around each particle that contains no neighbour
    within ``re``: the largest gap between consecutive directions atan2(y_j − y_i,
    x_j − x_i) of its neighbours, the wrap-around gap included (the scan region of Marrone
    et al. 2010, J. Comput. Phys. 229:3652, with a free axis; module docstring). 2π for a
    particle without neighbours; a neighbour at the particle's own position (r = 0) has no
    direction and is skipped."""
    n = pos.shape[0]
    out = np.empty(n)
    ang = np.empty(max(_max_degree(indptr), 1))
    for i in range(n):
        out[i] = _sector_of(i, pos, indptr, indices, re, ang)
    return out


@nb.njit(cache=True)
def _density_flags(kind, nd, n0, beta, walls):
    """Flags (int8) of the WALL and SOLID particles by ``nd < beta n0`` (module docstring);
    FLUID and DUMMY particles 0."""
    n = kind.shape[0]
    flag = np.zeros(n, dtype=np.int8)
    for i in range(n):
        if kind[i] == FLUID or kind[i] == DUMMY:
            continue
        if walls == 0 and kind[i] == WALL:
            continue
        if nd[i] < beta * n0:
            flag[i] = 1
    return flag


@nb.njit(cache=True)
def _sector_flags(pos, kind, nd, indptr, indices, re, n0, beta, walls, min_sector):
    """"sector" detector: FLUID by ``nd < beta n0`` and ``largest_empty_sector ≥ min_sector``
    (the sector computed only where an octant is empty: the same flags at a fraction of the
    cost), WALL/SOLID by density."""
    flag = _density_flags(kind, nd, n0, beta, walls)
    ang = np.empty(max(_max_degree(indptr), 1))
    for i in range(kind.shape[0]):
        if kind[i] != FLUID or nd[i] >= beta * n0:
            continue
        if min_sector > 0.5 * math.pi and _all_octants_taken(i, pos, indptr, indices, re):
            continue                                 # largest gap <= 90° < min_sector
        if _sector_of(i, pos, indptr, indices, re, ang) >= min_sector:
            flag[i] = 1
    return flag


@nb.njit(cache=True)
def _asymmetry_flags(pos, kind, nd, indptr, indices, re, n0, beta, beta_low, f_min, walls):
    """"asymmetry" detector: ``nd < beta n0`` and (FLUID: ``|F| ≥ f_min`` or
    ``nd < beta_low n0``)."""
    n = pos.shape[0]
    flag = _density_flags(kind, nd, n0, beta, walls)
    for i in range(n):
        if kind[i] != FLUID or nd[i] >= beta * n0:
            continue
        if nd[i] < beta_low * n0:
            flag[i] = 1
            continue
        fx, fy, _ = weighted_direction_sum(i, pos, indptr, indices, re)
        if 2.0 / n0 * math.sqrt(fx * fx + fy * fy) >= f_min:
            flag[i] = 1
    return flag


def detect_free_surface(pos, kind, nd, indptr, indices, re, n0, beta, beta_low, f_min, walls,
                        method="asymmetry", min_sector=MIN_SECTOR):
    """Flags (int8, 1 = free surface) for every particle; DUMMY particles are 0.

    ``pos`` (N, 2) [m]; ``kind`` (N,) int8; ``nd``: number density at ``pos`` (Eq. 5,
    radius ``re`` [m]), ``n0`` its lattice value; a CSR neighbour list with at least the
    pairs within ``re``. ``method`` (module docstring): "asymmetry" (FLUID flagged if
    ``nd < beta n0`` and (``|F| ≥ f_min`` or ``nd < beta_low n0``)) or "sector" (FLUID
    flagged if ``nd < beta n0`` and an empty sector of opening ``min_sector`` [rad]
    exists); WALL (if ``walls``) and SOLID flagged if ``nd < beta n0`` in both.
    """
    if method == "sector":
        if not 0.0 < min_sector <= 2.0 * math.pi:
            raise ValueError(f"min_sector must be in (0, 2π] rad, got {min_sector}")
        return _sector_flags(pos, kind, nd, indptr, indices, float(re), float(n0), float(beta),
                             int(walls), float(min_sector))
    if method == "asymmetry":
        return _asymmetry_flags(pos, kind, nd, indptr, indices, float(re), float(n0),
                                float(beta), float(beta_low), float(f_min), int(walls))
    raise ValueError(f"surface_detector (free-surface method) must be one of "
                     f"{SURFACE_DETECTORS}, got {method!r}")
