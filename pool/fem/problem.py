"""What a FEM pool run needs besides its scheme: the boundary conditions of each side of the
rectangle (:class:`Side`), the time-step control (:class:`Numerics`) and the problem itself
(:class:`Problem`: mesh, material, physical parameters, loads). SI units. The loop that
solves it is :mod:`pool.fem.solver`, which re-exports these names.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from skfem import MeshTri

SIDES = ("axis", "rim", "bottom", "top")
FLOW_BCS = ("no_slip", "symmetry", "surface", "lid", "open")
THERMAL_BCS = ("insulated", "fixed", "losses")


@dataclass(frozen=True)
class Side:
    """Boundary condition of one side of the rectangle.

    flow: ``no_slip`` (u = 0), ``symmetry`` (normal velocity 0, no shear: the axis, a
    symmetry plane), ``surface`` (normal velocity 0, tangential stress = the Marangoni stress
    plus the arc shear: the flat top surface), ``lid`` (u = ``lid_speed`` along the side),
    ``open`` (traction −``pressure`` n). thermal: ``insulated``, ``fixed`` (T = ``temperature``
    [K]), ``losses`` (radiation Eq. 11, convection Eq. 13, optionally evaporation, plus the arc
    heat flux where the problem has one on this side).
    """
    flow: str = "no_slip"
    thermal: str = "insulated"
    temperature: float = 0.0
    lid_speed: float = 0.0
    pressure: float = 0.0
    arc: bool = False

    def __post_init__(self):
        if self.flow not in FLOW_BCS:
            raise ValueError(f"flow boundary condition must be one of {FLOW_BCS}, got {self.flow!r}")
        if self.thermal not in THERMAL_BCS:
            raise ValueError(f"thermal boundary condition must be one of {THERMAL_BCS}, got {self.thermal!r}")


@dataclass(frozen=True)
class Numerics:
    """Time-step control and iteration tolerances (module docstring). SI units."""
    dt_initial: float = 1.0e-4
    dt_max: float = 2.0e-3
    dt_min: float = 1.0e-9
    rtol: float = 5.0e-3
    velocity_floor: float = 1.0e-3
    picard_tol: float = 5.0e-3
    picard_max: int = 2
    newton_tol: float = 1.0e-8
    newton_max: int = 30
    steady_tol: float = 0.0


@dataclass
class Problem:
    """Everything a FEM pool run needs besides its numerics.

    mesh: a :class:`skfem.MeshTri` with the boundaries ``axis``, ``rim``, ``bottom``, ``top``;
    sides: a :class:`Side` per boundary; material: :class:`pool.physics.materials.Material`;
    viscosity: μ(T) [Pa s] of nodal temperatures; thermal_expansion β [K-1] and gravity g
    [m s-2] of the Boussinesq force ρ β g (T − T_ref) (upwards, T_ref the melting
    temperature unless ``reference_temperature`` is given); mushy_constant C [kg m-3 s-1]
    and mushy_epsilon of the Carman–Kozeny drag; dsigma_dT(T) [N m-1 K-1] or None;
    arc_flux(s) [W m-2] and arc_shear(s) [Pa] (outward) along the sides with ``arc`` set,
    s the first coordinate; emissivity, heat_transfer_coefficient [W m-2 K-1],
    ambient_temperature [K], evaporation = [T_b, p_b, L_v, M] (L_v = 0: off);
    initial_temperature [K] (a number or a function of the nodal coordinates);
    flow: solve the momentum equation (False: conduction only); body_force: (F₀, F₁) [N m-3]
    on the scalar P2 nodes (``FemPool.sbasis``), added to the momentum equation (the Lorentz
    force of :mod:`pool.fem.lorentz`) or None.
    """
    mesh: MeshTri
    sides: dict
    material: object
    axisymmetric: bool = True
    viscosity: Callable = None
    thermal_expansion: float = 0.0
    gravity: float = 0.0
    reference_temperature: float | None = None
    mushy_constant: float = 1.0e7
    mushy_epsilon: float = 1.0e-3
    dsigma_dT: Callable | None = None
    arc_flux: Callable | None = None
    arc_shear: Callable | None = None
    emissivity: float = 0.0
    heat_transfer_coefficient: float = 0.0
    ambient_temperature: float = 300.0
    evaporation: tuple = (3134.0, 101325.0, 0.0, 0.055845)
    initial_temperature: object = 300.0
    flow: bool = True
    body_force: tuple | None = None

    def __post_init__(self):
        missing = [s for s in SIDES if s not in self.sides]
        if missing:
            raise ValueError(f"Problem.sides lacks {missing}")
        if self.flow and self.viscosity is None:
            raise ValueError("Problem.viscosity is required when flow is on")
