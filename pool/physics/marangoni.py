"""Marangoni (thermocapillary) force, paper §2.3 Eqs. 21–22 (Ito, Koshizuka et al. 2012).

    F_i^ma = δ_m Σ_j (C_j − C_i) φ'(|r_ij|) r_ij/|r_ij|,        (Eq. 21)
    C_i    = σ_i(T_i)/σ_0(T_0) · C_0,                              (Eq. 22)

φ' is the derivative of the potential shape of Eq. 17 (:mod:`pool.physics.surface_tension`), so
``C_i`` [N m-3] is the potential coefficient of Eq. 18 evaluated with σ(T_i): Eq. 22 is the
same thing as C_i = C(σ_i) because C is linear in σ. Eq. 21 is printed with ∂Φ/∂r; since
Φ = Cφ that would square C (wrong units), so the shape derivative φ' is meant. F^ma is a
force per unit depth [N m-1]; a = F/(ρ l0²) [m s-2].

Which particles (the paper: "C_i and C_j are the potential coefficients of particles at the
fluid surface"): the force acts on the *outermost* FLUID surface particles i (same flags
as Eq. 20, :func:`pool.physics.surface_tension.outermost_surface`); the sum runs over all material
neighbours j (FLUID and SOLID) within r_e. Check of this reading: on a flat lattice surface
with a uniform tangential gradient of σ, Eq. 21 gives the tangential force per particle
δ_m (dσ/dx) l0 / δ_m*, with δ_m* = −S / (2 Σ_j φ'(r_ij) x_ij²/r_ij) (:func:`consistent_delta_m`),
i.e. 0.333, 0.380 and 0.492 for r_e = 2.1, 3.1, 4.0 l0. For r_e = 3.1 l0 this is within 5 %
of the paper's δ_m = 0.4, so with this reading the paper's constant makes the discrete force
equal to the Marangoni stress dσ/ds per unit surface length. (Summing j over the outermost
row only would need δ_m* = 0.87: the paper's 0.4 would then halve the stress.)

Direction: for l0 < r < r_e, φ' > 0, so particle i is pulled towards neighbours of larger
C, i.e. of larger σ: surface flow from low to high surface tension.

``tangential_only=True`` removes the component along the surface normal (the paper does not;
on a surface with a normal temperature gradient Eq. 21 also has a normal part of order
(dσ/dn) l0 that the pressure absorbs). Default: as printed.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from ..numerics.particles import FLUID, SOLID
from .surface_tension import cut_sum, potential_coefficient, potential_shape_derivative

DELTA_M_PAPER = 0.4


def coefficient_field(sigma_of_T, sigma0, c0):
    """Eq. 22: C_i = σ_i(T_i)/σ_0 · C_0 [N m-3]. ``sigma_of_T`` [N m-1] per particle."""
    return np.ascontiguousarray(np.asarray(sigma_of_T, dtype=np.float64) / sigma0 * c0)


def coefficient_from_law(law, temperature, re, l0, T0=None):
    """Per-particle C_i [N m-3] from a σ(T) law (:mod:`pool.physics.surface_tension_laws`).

    Eq. 22 with C_0 = C(σ_0(T_0)) from Eq. 18; because C is linear in σ the result does
    not depend on the reference temperature ``T0`` [K] (optional, the paper's notation).
    """
    sig = law.sigma(np.asarray(temperature, dtype=np.float64))
    if T0 is None:
        return np.ascontiguousarray(potential_coefficient(sig, re, l0))
    s0 = float(law.sigma(np.array([T0]))[0])
    c0 = float(potential_coefficient(s0, re, l0))
    return coefficient_field(sig, s0, c0)


def row_tangential_sum(re: float, l0: float) -> float:
    """Σ_j φ'(r_ij) x_ij²/r_ij [m³] over the half plane (own row included) of the outermost
    particle of a flat 2-D lattice surface."""
    m = int(math.ceil(re / l0)) + 1
    x, y = np.meshgrid(np.arange(-m, m + 1), np.arange(-m, 1), indexing="ij")
    x = x.ravel() * l0
    y = y.ravel() * l0
    r = np.hypot(x, y)
    keep = (r > 0) & (r < re)
    r, x = r[keep], x[keep]
    return float((-(r - l0) * (r - re) * x * x / r).sum())


def consistent_delta_m(re: float, l0: float) -> float:
    """δ_m* = −S/(2 Σ_j φ' x²/r): the δ_m for which Eq. 21 gives exactly the Marangoni
    stress dσ/ds per unit length on a flat lattice surface. Dimensionless."""
    return -cut_sum(re, l0) / (2.0 * row_tangential_sum(re, l0))


@nb.njit(cache=True)
def marangoni_force(pos, kind, outer, normal, coef, indptr, indices, re, l0, delta_m,
                    tangential_only):
    """Eq. 21 on outermost FLUID particles (``outer`` = 1) [N m-1 per unit depth], (N, 2).

    ``coef``: per-particle C_i [N m-3] (Eq. 22); ``normal``: inward unit normals (used only
    when ``tangential_only``).
    """
    n = pos.shape[0]
    out = np.zeros((n, 2))
    for i in range(n):
        if outer[i] == 0 or kind[i] != FLUID:
            continue
        fx = 0.0
        fy = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            j = indices[k]
            if kind[j] != FLUID and kind[j] != SOLID:
                continue
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            r = math.sqrt(dx * dx + dy * dy)
            if r >= re or r == 0.0:
                continue
            f = (coef[j] - coef[i]) * potential_shape_derivative(r, re, l0) / r
            fx += f * dx
            fy += f * dy
        if tangential_only:
            fn = fx * normal[i, 0] + fy * normal[i, 1]
            fx -= fn * normal[i, 0]
            fy -= fn * normal[i, 1]
        out[i, 0] = delta_m * fx
        out[i, 1] = delta_m * fy
    return out


@nb.njit(cache=True)
def csf_marangoni_force(grad_sigma, normal, delta, vol):
    """Continuum Marangoni force on each band particle [N m-1]: the tangential part of the
    surface-tension gradient, F_i = (I − n̂_i n̂_i)·∇σ_i δ_i V (Brackbill, Kothe & Zemach
    1992, Eq. 17's ∇_s σ term). ``grad_sigma`` ∇σ [N m-2] (N, 2), ``normal`` outward unit
    normal, ``delta`` δ_s [m-1] (pool.numerics.interface), ``vol`` V [m²]; (N, 2)."""
    n = delta.shape[0]
    out = np.zeros((n, 2))
    for i in range(n):
        if delta[i] == 0.0:
            continue
        gn = grad_sigma[i, 0] * normal[i, 0] + grad_sigma[i, 1] * normal[i, 1]
        s = delta[i] * vol
        out[i, 0] = s * (grad_sigma[i, 0] - gn * normal[i, 0])
        out[i, 1] = s * (grad_sigma[i, 1] - gn * normal[i, 1])
    return out
