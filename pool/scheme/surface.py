"""The continuum surface model (``surface_forces.model = "continuum"``): every surface load
of the melt as a volume force on the interface band (Brackbill, Kothe & Zemach 1992).

    F_i = [ −σ κ n̂  +  (I − n̂n̂)·∇σ  −  p_arc n̂  +  τ_arc (I − n̂n̂)·e_x ] δ_s V

on each liquid particle of the band [N m-1 per unit depth]: surface tension
(:func:`pool.physics.surface_tension.csf_surface_tension_force`), the Marangoni stress
(:func:`pool.physics.marangoni.csf_marangoni_force`) and the arc's pressure and shear
(:func:`pool.physics.arc_forces.csf_arc_traction_force`), on the colour-function geometry of
:mod:`pool.numerics.interface` (normal n̂, curvature κ, surface delta δ_s with Σ V δ_s over
the band = the surface's length). The metal — liquid and solid — is one condensed phase for
the colour, so the pool's free surface runs on into the plate's surface; the loads act on
the liquid only. σ is evaluated at max(T, T_m) (the liquid–gas surface tension, not
extrapolated into the solid). Units SI.

The weld step (:mod:`pool.scheme.weld`) and the surface validation cases call
:func:`surface_forces` with the same defaults.
"""
from __future__ import annotations

import numpy as np

from ..numerics.interface import SUPPORT_FACTOR, corrected_gradient
from ..numerics.particles import FLUID
from ..physics.arc_forces import csf_arc_traction_force
from ..physics.marangoni import csf_marangoni_force
from ..physics.surface_tension import csf_surface_tension_force


def surface_forces(geo, pos, kind, condensed, sigma, indptr, indices, l0, p_arc=None,
                   tau_arc=None, capillary=True, marangoni=True):
    """Force per unit depth [N m-1], (N, 2), of the continuum surface model on the FLUID
    particles of the band ``geo`` (:func:`pool.numerics.interface.interface_fields` of the
    ``condensed`` particles, neighbour list ``indptr``/``indices`` of radius ≥ 3.1 l0);
    zero elsewhere.

    ``sigma``: σ [N m-1] at each particle (the caller evaluates σ(max(T, T_m))); ``p_arc``,
    ``tau_arc``: arc pressure and shear [Pa] at each particle's x (None: no arc load);
    ``capillary``/``marangoni``: switch the σκ and ∇_sσ terms.
    """
    n = pos.shape[0]
    vol = l0 * l0
    sigma = np.ascontiguousarray(sigma, dtype=np.float64)
    f = np.zeros((n, 2))
    if capillary:
        f += csf_surface_tension_force(sigma, geo["curvature"], geo["normal"], geo["delta"],
                                       vol)
    if marangoni:
        cond = np.ascontiguousarray(condensed, dtype=np.int8)
        grad_sigma = corrected_gradient(sigma, pos, cond, indptr, indices, SUPPORT_FACTOR * l0,
                                        vol)
        f += csf_marangoni_force(grad_sigma, geo["normal"], geo["delta"], vol)
    if p_arc is not None or tau_arc is not None:
        p = np.zeros(n) if p_arc is None else np.ascontiguousarray(p_arc, dtype=np.float64)
        t = np.zeros(n) if tau_arc is None else np.ascontiguousarray(tau_arc, dtype=np.float64)
        f += csf_arc_traction_force(p, t, geo["normal"], geo["delta"], vol)
    f[kind != FLUID] = 0.0
    return f
