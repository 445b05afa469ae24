"""Collision (overlap) guard between particles closer than ``col_dist`` (0.5 l0 in
Koshizuka's code; the flow step uses 0.9 l0, see :mod:`pool.numerics.projection`).

Koshizuka's standard MPS code (the "MPS Code User Group" sample the paper builds on; see
also Koshizuka, Shibata, Kondo & Matsunaga, *Moving Particle Semi-implicit Method*, 2018,
§3): a pair closer than ``col_dist`` that is approaching along the line of centres
exchanges normal momentum inelastically with restitution coefficient ``e`` (0.2).

Gather form (each i writes only its own velocity change), using the velocities from before
the collision pass, so the pair impulses are exactly antisymmetric:

* FLUID–FLUID (equal masses): Δu_i = ((1 + e)/2) ((u_j − u_i)·n) n, Δu_j = −Δu_i;
* FLUID–immobile (WALL, SOLID, DUMMY, infinite mass, u_j = 0 is not assumed, the stored
  wall velocity is used): Δu_i = (1 + e) ((u_j − u_i)·n) n.

n is the unit vector r_ij/|r_ij|; "approaching" means (u_j − u_i)·n < 0. Fluid momentum
is therefore conserved exactly by fluid–fluid collisions. Velocities in m s-1.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from .particles import FLUID


@nb.njit(cache=True, inline="always")
def _collision_row(i, pos, vel, kind, indptr, indices, c2, restitution):
    """Velocity change of FLUID particle i (both components)."""
    ax = 0.0
    ay = 0.0
    for k in range(nb.uint64(indptr[i]), nb.uint64(indptr[i + 1])):
        j = nb.uint64(indices[k])
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        r2 = dx * dx + dy * dy
        if r2 >= c2 or r2 == 0.0:
            continue
        r = math.sqrt(r2)
        nx = dx / r
        ny = dy / r
        vn = (vel[j, 0] - vel[i, 0]) * nx + (vel[j, 1] - vel[i, 1]) * ny
        if vn >= 0.0:
            continue  # separating
        if kind[j] == FLUID:
            f = 0.5 * (1.0 + restitution) * vn
        else:
            f = (1.0 + restitution) * vn
        ax += f * nx
        ay += f * ny
    return ax, ay


@nb.njit(cache=True)
def collision_velocity_change(pos, vel, kind, indptr, indices, col_dist, restitution):
    """Velocity change (N, 2) [m s-1] of every FLUID particle from the collision model."""
    n = pos.shape[0]
    dv = np.zeros((n, 2))
    c2 = col_dist * col_dist
    for i in range(n):
        if kind[i] != FLUID:
            continue
        dv[i, 0], dv[i, 1] = _collision_row(i, pos, vel, kind, indptr, indices, c2,
                                            restitution)
    return dv


@nb.njit(cache=True, parallel=True)
def collision_velocity_change_parallel(pos, vel, kind, indptr, indices, col_dist,
                                       restitution):
    """:func:`collision_velocity_change` over numba's threads (gather: bitwise the serial
    result)."""
    n = pos.shape[0]
    dv = np.zeros((n, 2))
    c2 = col_dist * col_dist
    for i in nb.prange(n):
        if kind[i] != FLUID:
            continue
        ax, ay = _collision_row(i, pos, vel, kind, indptr, indices, c2, restitution)
        dv[i, 0] = ax
        dv[i, 1] = ay
    return dv
