"""Steady, axisymmetric, laminar LTE argon TIG arc (arc-only model), scikit-fem.

Equations (Hsu, Etemadi & Pfender 1983, J. Appl. Phys. 54:1293, Eqs. 1-5; Delgado-Alvarez,
Mendez, Murphy & Ramirez-Argaez 2021, J. Phys. D 54:055001, Eqs. 1-7), SI units:

* mass           div(rho u) = 0
* momentum       rho (u . grad) u = -grad p + div tau + J x B   (gravity neglected: rho g ~ 10 N m-3
                 against J x B ~ 1e5-1e7 N m-3 in the arc; buoyant plumes in the cold far field
                 are not part of the arc-only model)
* energy         rho c_p u . grad T = div(kappa grad T) + J . E - 4 pi epsN(T) + (5 k_B / 2 e) J . grad T
* current        div(sigma grad phi) = 0,  J = -sigma grad phi,  E = -grad phi
* Ampere         B_theta = (mu0 / r) int_0^r J_z r' dr'  (via the current stream function H)

Discretisation: Taylor-Hood P2/P1 for (u, p), P2 for T, phi and H, quadrature order 4.
Nonlinear strategy: segregated Picard iteration (phi -> H, B -> flow -> energy) with
pseudo-time continuation (rho/dt, rho c_p/dt terms) and under-relaxation; the flow is
switched on after the conduction arc has formed. Convergence: max relative change of T, u
and phi per iteration below ``tolerance`` (relative change = max|x_new - x_old| / max|x_new|)
for 3 consecutive iterations; otherwise :class:`ArcNotConverged` is raised.

Boundary conditions (standard arc-only model): axial current density J_c uniform over the
cathode spot disc of radius r_c = sqrt(I / (pi J_c)) at the tip (Hsu, Etemadi & Pfender 1983;
the spot radius of Delgado-Alvarez et al. 2021, 0.99 mm at 200 A). Default
``cathode_spot = flat_tip``: the 60 deg cone is truncated by a flat face of radius r_c at
z = L, which is the spot (J_c enters axially, normal flux J_c; the rest of the cone and the rod
carry no current). Options: ``projected_disc`` (sharp cone, normal flux J_c |n_z| on the cone
within r < r_c: the same axial current density, entering over 1.7 mm of cone height),
``cone_area`` (sharp cone, normal flux J_c over the cone area I / J_c next to the tip,
projected radius 0.70 mm). Measured (200 A, 5 mm, coarse mesh): the spot shape sets the
near-cathode jet: T_max 20.1 kK (flat_tip) vs 16.0 kK (cone_area) and 14.5 kK
(projected_disc); the current leaving the sides of a sharp cone spreads at once and does not
heat the gas below the tip. Default mesh (33k dofs), 200 A: 5 mm T_max -7.1 %, v_max -9.6 %,
B_max -13.4 %, q_max +35.2 %, J_max -1.4 %, P_max -16.0 %; 10 mm -7.4, -7.7, -8.9, +13.6, -1.7,
-16.0 % vs Delgado-Alvarez et al. 2021 (anode profiles from the lumped P1 consistent-flux
density of arc.fem.sampling; first two anode cells split, arc.fem.mesh). A uniform disc of radius r_c bounds B_theta in the gas
by mu0 I / (2 pi r_c) = 40.4 mT at 200 A (attained at the spot edge), 10.0 % below their 5 mm
value 44.9 mT.

Measured causes of the remaining gaps (200 A, default mesh before the split of the first anode
cells; with it q_max is +35.2 % at 5 mm and +13.6 % at 10 mm, the rest within 1.5 %):

* B_max, P_max, v_max (cathode region): the current leaves the 3000 K spot face into gas that
  is cold right below it (5 mm, on the axis: T = 4.7, 11.9, 16.3, 19.3, 20.2 kK at 0.02, 0.1,
  0.3, 0.6, 1.0 mm below the tip; the gas beside the spot edge is hotter, 10-11 kK) and spreads
  at once: the current inside r < r_c is 184, 158, 130, 98, 73 A at those depths. The
  reference's 44.9 mT needs all 200 A inside 0.89 mm, i.e. a current constricted below the
  spot by a hot core at the tip; with the weaker constriction the magnetic pumping (~ J B) and
  hence v_max and the stagnation pressure P_max (~ rho v^2) stay low together (v -10 %,
  P -17 % at 5 mm).
* q_max and the Hsu axial band near the anode (anode region): the axial heat flux splits into
  conduction 6.58e7, electron condensation 3.32e7 and electron enthalpy 0.16e7 W m-2 at 5 mm
  (10 mm: 4.59e7, 2.05e7, 0.10e7); the reference minus J_max phi_w leaves ~4.0e7 (5 mm) and
  ~3.6e7 W m-2 (10 mm) for conduction. The conduction through the anode boundary layer scales
  with the Kirchhoff potential S(T) = int_1000K^T kappa dT of the plasma above it: the axis
  temperature 1 mm above the anode is 16.8 kK (5 mm) and 14.9 kK (10 mm) against Hsu et al.'s
  12-13 kK, and S(14.9 kK) / S(12.5 kK) = 9.7e3 / 4.5e3 W m-1 = 2.1. So the excess q_max and the
  too hot near-anode axis (+19.5 % at z = 1 mm) are one gap: the column cools too little
  between mid-gap and the anode (10 mm: 20.3 kK at 9 mm, 16.3 kK at 5 mm, 14.9 kK at 1 mm).
* Cathode surface temperature (session 6, 5 mm, default mesh): 3600 K instead of 3000 K moves
  every maximum by < 1 % (T_max -7.0, v_max -10.1, B_max -13.5, q_max +34.6, J_max -1.7,
  P_max -16.9 % against -7.1, -9.6, -13.4, +35.2, -1.4, -16.0 %): the cathode-side gap is not
  set by the spot temperature.
* Tried and not adopted (measured, 5 mm): an electron temperature T_e = max(T, T_edge) in the
  near-electrode layer (electrons kept at the layer-edge temperature, like sigma), i.e. no
  (5 k_B/2e) J . grad T_e inside the layer and (5 k_B/2e) J T_e(edge) delivered to the anode:
  T_max -3.9 %, v_max -7.4 %, P_max -14.3 %, J_max +2.5 %, B_max unchanged, q_max +43.5 %. It
  departs from the specified LTE term (5 k_B/2e) J . grad T and closes no gap.
* Diagnostics of session 9 (experiments only, default mesh, errors against Delgado-Alvarez et
  al. at 5 mm / 10 mm; T_max, v_max, B_max, q_max, J_max, P_max):
  - adiabatic spot face (no heat into the cathode through the spot; the rest of the cathode
    at 3000 K): T_max reaches the 30 kK top of the property table under the tip (+38 / +37 %),
    v_max +25 / +22 %, B_max -13.5 / -8.8 % (unchanged), q_max +61 / +31 %, J_max +3 / +3 %,
    P_max +20 / +8 %. With the fixed 3000 K face the spot takes 90 W (5 mm) from the gas.
  - ``cone_area`` spot at 5 mm: B_max +22.7 % (55.1 mT, the spot edge at 0.70 mm), but
    T_max -27 %, v_max -30 %, J_max -25 %, P_max -33 %.
  - the electron-enthalpy term (5 k_B/2e) J . grad T switched off everywhere (not the
    specified model): T_max +1.2 / +1.3 %, v_max -3.9 / -2.9 %, B_max -13.4 / -9.0 %,
    q_max +19 / +5.5 %, J_max +11 / +22 %, P_max -7.5 / -13 %; switched off only within the
    0.1 mm layer of the cathode (5 mm): -4.1, -7.5, -13.5, +37, -1.0, -13.8 %.
  - anode at 1809 K (iron melting point) instead of 1000 K (5 mm): q_max +33.5 % (+35.2 %),
    the other maxima within 0.3 %.
  - domain radius 24 mm instead of 12 mm (session 10, 5 mm): every maximum within 0.2 %
    (q_max +35.3 %, P_max -15.9 %), so the open outer boundary does not set the gaps; rod
    radius 1.2 mm instead of 1.6 mm: T_max -6.7, v_max -8.9, B_max -12.4, q_max +35.9,
    J_max -1.1, P_max -14.9 %; gas inlet annulus out to 8 mm instead of 5 mm: within 1.1
    points of the default. The electrode and nozzle geometry do not set them either.
  - session 13 (default mesh, 200 A): B_max against the arc length: 38.94, 38.87, 38.73 and
    38.46 mT at 3, 5, 7.5 and 10 mm (-1.2 % from 3 to 10 mm). B_max is a near-cathode
    quantity, set by the spot, and the anode 3-10 mm away hardly moves it. The reference gives
    44.9 and 42.2 mT at 5 and 10 mm (-6.0 %), and both values are above the 40.4 mT of the
    uniform disc. Reaching 44.9 mT would take a current constricted well inside the spot: all
    200 A within 0.89 mm (uniform), or a Gaussian of standard deviation 0.40 mm, whose axis
    current density is 2.0e8 A m-2 = 3 J_c. The near-electrode layer on the current-carrying
    surfaces only (spot face and anode, not the cone and rod, which carry no current):
    5 mm -7.0, -9.3, -12.8, +35.5, -1.4, -15.5 %; 10 mm -7.3, -7.3, -7.7, +14.0, -1.6,
    -15.2 %. That is within 0.7 points of the default, so the layer around the cone is not
    what spreads the current.
  So B_max is set by the spot geometry alone: no thermal change moves it, the flat disc of
  radius r_c caps it at 40.4 mT and the cone-area spot overshoots to 55.1 mT. The jet deficit
  (T_max, v_max, P_max) comes mainly from the electron-enthalpy sink in the first ~1 mm below
  the tip, where the emitted electrons are heated from the 3000 K cathode to the 20 kK core
  (there (5 k_B/2e) J . grad T is of the order of the Joule heating, ~1e12 W m-3); this is a
  term of the specified model, and removing it moves J_max and q_max away from the reference.
* Sensitivity to the radiation loss (experiment only, 10 mm, epsN doubled; the table's
  absorption radius is not stated by its source): q_max +18.0 -> +7.7 %, axis T at 1 mm
  14.9 -> 14.2 kK, at 5 mm 16.3 -> 15.6 kK (inside Hsu's band), but T_max -7.4 -> -10.0 %,
  v_max -7.7 -> -10.6 %, P_max -17.6 -> -23.6 %, J_max -0.7 -> +7.4 %. The anode-side gap is
  sensitive to the net emission coefficient; the cathode-side gap is not closed by it. Mesh study (mesh_factor 1 -> 2, 35k -> 137k dofs), change of the maxima, 10 mm: T 0.47, v 1.25,
B 2.2, q 0.96, J 0.26, P 1.05 %; 5 mm: T 0.28, v 0.07, B 1.72, q 0.04, J 0.02, P 0.25 %
(before the anode split below, with the edge-midpoint flux recovery: q 1.5 %). Before the split of the first two anode
cells (arc.fem.mesh.ANODE_SPLIT_CELLS) the 10 mm q_max changed by 4.0 % (lumped P1 flux; 4.5 %
with the consistent P1 projection, 5.2 % with the edge midpoints) and the axis conduction flux
by 5.5 % (4.52e7 -> 4.28e7 W m-2): the anode boundary layer was under-resolved there (first
cell on the axis 74 um, against 37 um at 5 mm). Raising the grading of the whole gap instead
coarsened the cells towards the cathode and the iteration stalled (relative change 6e-4,
T_max 24.4 kK instead of 20.2 kK); splitting the first two cells leaves every other node in
place: 10 mm q_max 6.66e7 -> 6.41e7 W m-2 (the old refined-mesh value was 6.40e7).
Sensitivity to the layer thickness (5 mm, mesh_factor 0.5): 0.2 mm instead of 0.1 mm gives
T_max -5 %, v_max -8 %, J_max -9 %, P_max -10 %; thinner (session 6, default mesh, errors
against Delgado-Alvarez et al.): 0.05 / 0.03 mm give v_max -6.6 / -6.2 %, P_max -12.3 / -11.9 %,
B_max -13.2 / -12.9 % (0.1 mm: -9.6, -16.0, -13.4 %) but J_max +14 / +36 % and q_max +51 / +70 %:
the anode current constricts, so no layer thickness closes the cathode-side gap. Further: T = T_c on the cathode, phi = 0 and T = T_a on the anode,
argon at 300 K entering through the annulus Rc < r < R_nozzle at the top with uniform
velocity (gas flow given at 300 K, 1 atm), open boundaries (zero traction, i.e. ambient
pressure) at the side and the top beyond the nozzle, T = 300 K on the top, zero conductive
flux at the side, symmetry on the axis.

Near-electrode layer: LTE sigma(T) vanishes at the electrode temperatures (3000 K, 1000 K),
so LTE alone cannot pass the current into the electrodes; physically the non-equilibrium
sheath/pre-sheath keeps the electron density high over roughly an ambipolar diffusion length
(~0.1 mm; Lowke & Tanaka 2006, J. Phys. D 39:3634, LTE-diffusion approximation). Within a
layer of physical thickness delta = ``electrode_layer_thickness_m`` (default 0.1 mm) of an
electrode, sigma = max(sigma(T), sigma(T_edge)), T_edge the temperature at the layer edge on
the ray from the nearest electrode point. The layer is a fixed physical length, not a mesh
element (the earlier element-layer rule made the current path depend on the first cell size
and, at 10 mm, let a cold second cell row above the anode block the current: 60 V). Joule
heating uses the same sigma (J.E = sigma |grad phi|^2, so int J.E = I V exactly).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu
from skfem import (Basis, ElementTriP1, ElementTriP2, ElementVector, FacetBasis, Functional, asm,
                   condense)
from skfem.helpers import dot, grad

from arc.fem.forms import (axisym_boundary_flux, axisym_diffusion, axisym_mass, axisym_source,
                           backflow_stabilisation, body_force_load, energy_operator, oseen_operator,
                           stream_function_load, stream_function_operator)
from arc.fem.mesh import ArcGeometry, build_mesh
from arc.fem.settings import FemArcSettings
from arc.properties import ELECTRON_ENTHALPY_COEFF, ArgonLTE

MU0 = 4.0e-7 * np.pi
G_ACC = 9.81
T_AMB = 300.0
U_DIVERGED = 3000.0   # m/s: far above any argon arc velocity at <= 400 A; stop and diagnose
ELECTRODES = ("cathode_spot", "cathode", "anode")


class ArcNotConverged(RuntimeError):
    """The nonlinear iteration did not reach the tolerance; nothing is written."""


@dataclass
class ArcState:
    """Converged (or last) discrete state and everything needed to post-process it."""
    mesh: object
    geometry: ArcGeometry
    basis: Basis
    flow_basis: Basis
    T: np.ndarray
    phi: np.ndarray
    H: np.ndarray
    x: np.ndarray                 # flow vector (u_r, u_z, p)
    sigma_eff: np.ndarray         # quadrature-point sigma used for phi
    current_A: float
    settings: FemArcSettings
    inflow_velocity: float
    iterations: int = 0
    converged: bool = False
    history: list = field(default_factory=list)
    wall_s: float = 0.0
    gas: ArgonLTE = None
    diagnostics: dict = field(default_factory=dict)

    @property
    def dofs(self) -> int:
        return int(self.T.size + self.phi.size + self.H.size + self.x.size)


def _lu_solve(A, b, D, x0):
    """Solve A x = b with Dirichlet DOFs D fixed to x0[D] (SuperLU)."""
    I = np.setdiff1d(np.arange(A.shape[0]), D)
    x = x0.copy()
    rhs = b[I] - A[I][:, D] @ x0[D]
    x[I] = splu(A[I][:, I].tocsc(), permc_spec="COLAMD").solve(rhs)
    return x


class ArcSolver:
    def __init__(self, inputs: dict, s: FemArcSettings, progress: bool = True):
        self.inp, self.s, self.progress = inputs, s, progress
        self.I = inputs["current_A"]
        self.gas = ArgonLTE()
        # spot: the part of the cone next to the tip whose surface area is I / J_c, so that the
        # normal current density on it is J_c (equivalent radius sqrt(I/(pi J_c)));
        # projected radius on the cone of half angle theta: r_p = sqrt(I sin(theta) / (pi J_c)).
        self.spot_equivalent_radius = np.sqrt(self.I / (np.pi * s.cathode_spot_current_density_A_m2))
        half = np.radians(0.5 * inputs["cathode_tip_angle_deg"])
        r_flat = 0.0
        if s.cathode_spot == "cone_area":
            r_spot = self.spot_equivalent_radius * np.sqrt(np.sin(half))
        else:
            r_spot = self.spot_equivalent_radius
            if s.cathode_spot == "flat_tip":
                r_flat = r_spot
        self.g = ArcGeometry(inputs["arc_length_m"], inputs["cathode_tip_angle_deg"], s.cathode_radius_m,
                             r_spot, s.nozzle_radius_m, s.domain_radius_m, s.cathode_length_m, r_flat)
        self.m = build_mesh(self.g, s.mesh_factor)
        self.bT = Basis(self.m, ElementTriP2(), intorder=4)
        self.bF = Basis(self.m, ElementVector(ElementTriP2()) * ElementTriP1(), intorder=4)
        self.ub, self.pb = self.bF.split_bases()
        self.ui, self.pi = self.bF.split_indices()
        self.fb_spot = FacetBasis(self.m, ElementTriP2(), facets="cathode_spot", intorder=4)
        self.fb_open_F = FacetBasis(self.m, self.bF.elem, facets=["side", "top"], intorder=4)
        self.fb_open_u = FacetBasis(self.m, ElementVector(ElementTriP2()), facets=["side", "top"], intorder=4)
        self.fb_open_T = FacetBasis(self.m, ElementTriP2(), facets=["side", "top"], intorder=4)
        self.r_q = self.bT.global_coordinates().value[0]
        self.nq = self.r_q.shape
        # element size at quadrature points (P2: half the element diameter)
        area = self.bT.dx.sum(axis=1) / np.maximum(self.r_q.mean(axis=1), 1e-30) / self.bT.dx.shape[1] * self.bT.dx.shape[1]
        ph = self.m.p[:, self.m.t]
        area = 0.5 * np.abs((ph[0, 1] - ph[0, 0]) * (ph[1, 2] - ph[1, 0]) - (ph[0, 2] - ph[0, 0]) * (ph[1, 1] - ph[1, 0]))
        self.h_q = np.repeat(np.sqrt(2.0 * area)[:, None] * 0.5, self.nq[1], axis=1)
        # near-electrode layer: quadrature points within electrode_layer_thickness_m of an
        # electrode and the probe of T at the layer edge on the ray from the nearest surface point
        self.layer_index, self.layer_probe = self.layer_probes(self.bT.global_coordinates().value)
        # Dirichlet sets
        self.DT = self.bT.get_dofs(["anode", "cathode_spot", "cathode", "inlet", "top"]).all()
        self.Dphi = self.bT.get_dofs("anode").all()
        self.DH = self.bT.get_dofs("axis").all()
        wall = ["anode", "cathode_spot", "cathode"]
        self.DF = np.unique(np.concatenate([
            self.bF.get_dofs("axis").all(["u^1^1"]),
            self.bF.get_dofs(wall).all(["u^1^1", "u^2^1"]),
            self.bF.get_dofs("inlet").all(["u^1^1", "u^2^1"]),
        ]))
        self.inlet_uz = self.bF.get_dofs("inlet").all(["u^2^1"])
        # inflow: volumetric flow at 300 K, 1 atm, uniform over the annulus
        Q = inputs["gas_flow_lpm"] * 1e-3 / 60.0
        self.U_in = Q / (np.pi * (s.nozzle_radius_m ** 2 - s.cathode_radius_m ** 2))
        # spot current: uniform normal flux J_c, rescaled so that 2 pi int j r ds = I exactly
        # (the rescaling only absorbs quadrature error; it is 1 to ~1e-12 on the straight cone)
        if s.cathode_spot == "cone_area":
            jn = s.cathode_spot_current_density_A_m2 * np.ones_like(self.fb_spot.normals[1])
        else:   # axial (projected) current density J_c: normal flux J_c |n_z|
            jn = s.cathode_spot_current_density_A_m2 * np.abs(self.fb_spot.normals[1])

        @Functional
        def _tot(w):
            return w.q * w.x[0]

        tot = 2.0 * np.pi * _tot.assemble(self.fb_spot, q=jn)
        self.spot_flux = jn * self.I / tot
        self.spot_scale = self.I / tot
        self.F_phi = -asm(axisym_boundary_flux, self.fb_spot, q=self.spot_flux)
        # stream-function operator (constant): factorise once
        AH = asm(stream_function_operator, self.bT)
        self.IH = np.setdiff1d(np.arange(self.bT.N), self.DH)
        self.luH = splu(AH[self.IH][:, self.IH].tocsc())
        self.M = asm(axisym_mass, self.bT).tocsc()
        self.luM = splu(self.M)
        self.rho_amb = float(self.gas.rho(T_AMB))

    # ---- helpers -------------------------------------------------------------------
    def log(self, msg):
        if self.progress:
            print(msg, flush=True)

    def initial_temperature(self):
        r, z = self.bT.doflocs
        g = self.g
        Tc = 15000.0 * np.exp(-(r / 1.2e-3) ** 2) * np.clip((g.arc_length + 1.0e-3 - z) / 1.0e-3, 0.0, 1.0)
        T = T_AMB + Tc
        T = self._apply_T_bc(T)
        return T

    def _apply_T_bc(self, T):
        s = self.s
        T = T.copy()
        T[self.bT.get_dofs(["inlet", "top"]).all()] = T_AMB
        T[self.bT.get_dofs(["cathode_spot", "cathode"]).all()] = s.cathode_temperature_K
        T[self.bT.get_dofs("anode").all()] = s.anode_temperature_K
        return T

    def electrode_segments(self):
        """Straight electrode boundary facets: end points a, b (2, nf) and the unit normal n
        (2, nf) pointing into the gas."""
        m = self.m
        f = np.concatenate([m.boundaries[name] for name in ELECTRODES])
        a, b = m.p[:, m.facets[0, f]], m.p[:, m.facets[1, f]]
        t = b - a
        n = np.array([-t[1], t[0]]) / np.hypot(t[0], t[1])
        cen = m.p[:, m.t[:, m.f2t[0, f]]].mean(axis=1)
        n *= np.sign(((cen - 0.5 * (a + b)) * n).sum(axis=0))
        return a, b, n

    def layer_probes(self, x):
        """Near-electrode layer of physical thickness delta = electrode_layer_thickness_m.

        For points x (2, ...) closer than delta to an electrode, the layer-edge point
        x_s + delta e (x_s: nearest electrode point, e: unit vector from x_s to x, the facet
        normal at the surface itself) and the probe matrix of T there. Returns (flat index of
        the layer points in x, sparse probe matrix (n_layer, N))."""
        d = self.s.electrode_layer_thickness_m
        a, b, n = self.electrode_segments()
        X = x.reshape(2, -1)
        best = np.full(X.shape[1], np.inf)
        xs = np.zeros_like(X)
        ns = np.zeros_like(X)
        t = b - a
        tt = (t * t).sum(axis=0)
        for k0 in range(0, X.shape[1], 4000):
            P = X[:, k0:k0 + 4000, None]
            s = np.clip(((P - a[:, None, :]) * t[:, None, :]).sum(axis=0) / tt, 0.0, 1.0)
            Q = a[:, None, :] + s[None] * t[:, None, :]
            dist = np.hypot(*(P - Q))
            j = np.argmin(dist, axis=1)
            i = np.arange(j.size)
            best[k0:k0 + 4000] = dist[i, j]
            xs[:, k0:k0 + 4000] = Q[:, i, j]
            ns[:, k0:k0 + 4000] = n[:, j]
        idx = np.nonzero(best < d)[0]
        e = X[:, idx] - xs[:, idx]
        le = np.hypot(*e)
        e = np.where(le > 1e-12 * d, e / np.maximum(le, 1e-300), ns[:, idx])
        pref = xs[:, idx] + d * e
        return idx, self.bT.probes(pref).tocsr()

    def sigma_effective(self, T, x_index=None, probe=None, Tq=None):
        """sigma at the quadrature points with the near-electrode layer: sigma = max(sigma(T),
        sigma(T_edge)) within delta of an electrode, T_edge = T at the layer edge on the ray
        from the nearest electrode point (a stand-in for the non-equilibrium electron density
        of the sheath/pre-sheath, which LTE cannot represent). The same sigma serves current
        continuity, J and the Joule heating J.E = sigma |grad phi|^2."""
        if Tq is None:
            Tq = self.bT.interpolate(T).value
        idx = self.layer_index if x_index is None else x_index
        P = self.layer_probe if probe is None else probe
        sig = self.gas.sigma(Tq)
        flat = sig.reshape(-1)
        flat[idx] = np.maximum(flat[idx], self.gas.sigma(P @ T))
        return sig

    def solve_phi(self, sig):
        A = asm(axisym_diffusion, self.bT, k=sig)
        return _lu_solve(A.tocsr(), self.F_phi, self.Dphi, np.zeros(self.bT.N))

    def current_density(self, phi, sig):
        gp = self.bT.interpolate(phi).grad
        return -sig * gp[0], -sig * gp[1], gp

    def solve_H(self, Jr, Jz):
        F = asm(stream_function_load, self.bT, Jr=Jr, Jz=Jz)
        H = np.zeros(self.bT.N)
        H[self.IH] = self.luH.solve(F[self.IH])
        return H

    def project(self, f_q):
        return self.luM.solve(asm(axisym_source, self.bT, f=f_q))

    # ---- sub-problems -----------------------------------------------------------------
    def solve_flow(self, x, T, Jr, Jz, B, dt):
        gas = self.gas
        Tq = self.bT.interpolate(T)
        rho = gas.rho(Tq.value)
        mu = gas.mu(Tq.value)
        dlnrho = (np.log(gas.rho(Tq.value + 1.0)) - np.log(gas.rho(Tq.value - 1.0))) / 2.0
        glnrho = np.array([dlnrho * Tq.grad[0], dlnrho * Tq.grad[1]])
        uold = self.ub.interpolate(x[self.ui])
        wvel = uold.value
        # local pseudo-time step: dt_loc = min(dt, cfl h / |u|)
        speed = np.sqrt(wvel[0] ** 2 + wvel[1] ** 2)
        m = rho * np.maximum(1.0 / dt, speed / (self.s.cfl * self.h_q))
        F = np.array([-Jz * B + m * wvel[0], Jr * B + m * wvel[1]])
        A = asm(oseen_operator, self.bF, mu=mu, rho=rho, m=m, glnrho=glnrho, wvel=wvel)
        wb = self.fb_open_u.interpolate(x[self.ui])
        Tb = self.fb_open_T.interpolate(T).value
        A = A + asm(backflow_stabilisation, self.fb_open_F, rho=gas.rho(Tb), wvel=wb)
        b = asm(body_force_load, self.bF, F=F)
        x0 = x.copy()
        x0[self.DF] = 0.0
        x0[self.inlet_uz] = -self.U_in
        return _lu_solve(A.tocsr(), b, self.DF, x0)

    def energy_system(self, T, u_q, Jr, Jz, joule):
        """Assembled linearised energy system (A, b) about T (pseudo-time term included;
        at a converged state it cancels: A T - b is the steady residual)."""
        gas = self.gas
        dt = self.s.pseudo_dt_energy_s
        Tq = self.bT.interpolate(T).value
        rho, cp, kap = gas.rho(Tq), gas.cp(Tq), gas.kappa(Tq)
        beta = np.array([rho * cp * u_q[0] - ELECTRON_ENTHALPY_COEFF * Jr,
                         rho * cp * u_q[1] - ELECTRON_ENTHALPY_COEFF * Jz])
        bn = np.sqrt(beta[0] ** 2 + beta[1] ** 2) + 1e-30
        Pe = bn * self.h_q / (2.0 * kap)
        Pc = np.maximum(Pe, 1e-3)
        xi = np.where(Pe > 1e-3, 1.0 / np.tanh(Pc) - 1.0 / Pc, Pe / 3.0)
        tau = self.h_q / (2.0 * bn) * xi
        dU = gas.du_rad_dT(Tq)
        U = gas.u_rad(Tq)
        speed = np.sqrt(u_q[0] ** 2 + u_q[1] ** 2)
        inv_dt = np.maximum(1.0 / dt, speed / (self.s.cfl * self.h_q))
        mcoef = rho * cp * inv_dt + dU
        src = joule - U + dU * Tq + rho * cp * inv_dt * Tq
        A = asm(energy_operator, self.bT, m=mcoef, beta=beta, k=kap, tau=tau)
        b = asm(axisym_source, self.bT, f=src)
        return A.tocsr(), b

    def solve_energy(self, T, u_q, Jr, Jz, joule):
        A, b = self.energy_system(T, u_q, Jr, Jz, joule)
        Tn = _lu_solve(A, b, self.DT, self._apply_T_bc(T))
        # safeguard only (the property tables clamp below 300 K); not active at convergence
        return np.clip(Tn, 50.0, self.gas.T_max - 1.0)

    def interpolate_state(self, other: "ArcState"):
        """(T, x) of a converged state on another mesh, interpolated onto this mesh's DOFs
        (warm start for the mesh-refinement study; the result is re-converged here)."""
        osv = other.diagnostics["solver"]
        c = np.array([[0.5 * self.g.domain_radius], [0.5 * self.g.arc_length]])

        def inside(p):   # boundary points nudged 1e-9 (relative) towards the gas interior
            return p + 1e-9 * (c - p)

        T = osv.bT.probes(inside(self.bT.doflocs)) @ other.T
        x = np.zeros(self.bF.N)
        for k, name in enumerate(["u^1^1", "u^2^1"]):
            d = self.bF.get_dofs(elements=True).all([name])
            n = d.size
            vals = osv.ub.probes(inside(self.bF.doflocs[:, d])) @ other.x[osv.ui]
            x[d] = vals[k * n:(k + 1) * n]
        dp = self.bF.get_dofs(elements=True).all(["u^2"])
        x[dp] = osv.pb.probes(inside(self.bF.doflocs[:, dp])) @ other.x[osv.pi]
        return self._apply_T_bc(T), x

    # ---- driver -----------------------------------------------------------------------
    def run(self, warm: "ArcState | None" = None) -> ArcState:
        s = self.s
        t0 = time.perf_counter()
        T = self.initial_temperature()
        x = np.zeros(self.bF.N)
        phi = np.zeros(self.bT.N)
        if warm is not None:
            T, x = self.interpolate_state(warm)
        hist = []
        n_ok = 0
        converged = False
        n_thermal = 0 if (not s.flow or warm is not None) else 15
        it = 0
        dt = s.pseudo_dt_s
        for it in range(1, s.max_iterations + 1):
            sig = self.sigma_effective(T)
            try:
                phi_new = self.solve_phi(sig)
            except RuntimeError as exc:
                raise ArcNotConverged(f"current-continuity solve failed at iteration {it}: {exc}") from exc
            Jr, Jz, gp = self.current_density(phi_new, sig)
            joule = sig * (gp[0] ** 2 + gp[1] ** 2)
            H = self.solve_H(Jr, Jz)
            B = MU0 * self.bT.interpolate(H).value / self.r_q
            flow_on = s.flow and it > n_thermal
            if flow_on:
                try:
                    x_new = self.solve_flow(x, T, Jr, Jz, B, dt)
                except RuntimeError as exc:
                    raise ArcNotConverged(f"flow solve failed at iteration {it} (max |u| = "
                                          f"{np.abs(x[self.ui]).max():.3g} m/s): {exc}") from exc
                x_new = x + s.relaxation * (x_new - x)
            else:
                x_new = x
            u_q = self.ub.interpolate(x_new[self.ui]).value
            T_new = self.solve_energy(T, u_q, Jr, Jz, joule)
            T_new = T + s.relaxation * (T_new - T)
            iT = int(np.argmax(np.abs(T_new - T)))
            dT = np.abs(T_new - T).max() / np.abs(T_new).max()
            du = (np.abs(x_new[self.ui] - x[self.ui]).max() / max(np.abs(x_new[self.ui]).max(), 1e-30)
                  if flow_on else 0.0)
            dphi = np.abs(phi_new - phi).max() / max(np.abs(phi_new).max(), 1e-30)
            T, x, phi = T_new, x_new, phi_new
            hist.append((it, dT, du, dphi))
            if self.progress and (it % 10 == 0 or it < 5):
                umax = np.abs(x[self.ui]).max()
                self.log(f"it {it:4d}  dT {dT:.2e}  du {du:.2e}  dphi {dphi:.2e}  "
                         f"Tmax {T.max():8.0f} K  umax {umax:7.1f} m/s  V_spot {2.0 * np.pi * (phi @ self.F_phi) / self.I:6.2f} V  dT@({self.bT.doflocs[0, iT]*1e3:.2f},{self.bT.doflocs[1, iT]*1e3:.2f}) mm T={T[iT]:.0f}")
            umax = float(np.abs(x[self.ui]).max())
            if not np.all(np.isfinite(T)) or not np.all(np.isfinite(x)) or umax > U_DIVERGED:
                raise ArcNotConverged(
                    f"iteration diverged at iteration {it}: max |u| = {umax:.3g} m/s, "
                    f"T_max = {float(np.nanmax(T)):.0f} K (try a smaller fem.relaxation or fem.cfl)")
            if max(dT, du, dphi) < s.tolerance and (flow_on or not s.flow):
                n_ok += 1
                if n_ok >= 3:
                    converged = True
                    break
            else:
                n_ok = 0
        wall = time.perf_counter() - t0
        st = ArcState(self.m, self.g, self.bT, self.bF, T, phi, H, x, sig, self.I, s, self.U_in,
                      iterations=it, converged=converged, history=hist, wall_s=wall, gas=self.gas)
        st.diagnostics["solver"] = self
        self.log(f"{'converged' if converged else 'NOT converged'} after {it} iterations, {wall:.1f} s, "
                 f"{st.dofs} dofs")
        return st
