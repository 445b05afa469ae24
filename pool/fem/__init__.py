"""The Eulerian FEM weld pool (stage 2, ``model: fem``) on scikit-fem.

The standard formulation of stationary-arc weld-pool models: a fixed, flat top surface,
incompressible Navier–Stokes with Boussinesq buoyancy and the temperature-dependent
viscosity of liquid iron, the energy equation in enthalpy form with the MPS pool's tables,
latent heat and liquid fraction (paper Eqs. 8–9, 14–15), and the solid held by a
Carman–Kozeny drag (Voller & Prakash 1987). On the top surface: no penetration, the
tangential stress dσ/dT ∂T/∂s + τ_arc (the Marangoni stress of any σ(T) law of
:mod:`pool.physics.surface_tension_laws` plus the arc shear), the arc heat flux less radiation
(Eq. 11) and convection (Eq. 13). The arc pressure does not act: a flat surface cannot be
depressed (docs/model.md, section 10).

Two geometries: ``axisymmetric`` (a disc under the arc axis, the spot weld's real geometry)
and ``planar`` (the paper's cross-section, per metre of depth). Modules, downwards:
:mod:`~pool.fem.mesh` and :mod:`~pool.fem.assembly` (numerics), :mod:`~pool.fem.forms` and
:mod:`~pool.fem.energy` (physics), :mod:`~pool.fem.problem` (sides, numerics, problem),
:mod:`~pool.fem.solver` (the step and its control),
:mod:`~pool.fem.run` (the loop, records, checkpoints), :mod:`~pool.fem.output` and
:mod:`~pool.fem.plots` (I/O).
"""
