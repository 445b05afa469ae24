"""Typed configuration of a pool case (defaults = the paper's Table 5 conduction-mode plate).

A case is a nested mapping with the sections ``plate``, ``material``, ``surface``,
``numerics`` and ``output``; :meth:`PoolCase.from_dict` rejects unknown keys and bad values
with a :class:`coupling.config.ConfigError` naming the key (e.g. ``numerics.safety_factor``). All values SI.

=====================================  =========  ==================  ===========================
key                                    type       default             allowed
=====================================  =========  ==================  ===========================
mode                                   str        "conduction"        "conduction" | "flow" (pool.scheme.weld)
model                                  str        "mps"               "mps" (particles) | "fem" (pool.fem)
plate.nx                               int        121                 >= 3
plate.ny                               int        41                  >= 3
plate.spacing                          float [m]  1.5e-4 (r0)         > 0
plate.initial_temperature              float [K]  300.0               > 0
plate.position_jitter                  float [l0] 0.0                 0 .. 0.1 (ensemble perturbation)
plate.seed                             int        0                   >= 0 (jitter random stream)
material.name                          str        "iron_table5"       any
material.density                       float      7000.0              > 0   [kg m-3]
material.cp_solid                      float      450.0               > 0   [J kg-1 K-1]
material.cp_liquid                     float      795.0               > 0   [J kg-1 K-1]
material.melting_temperature           float      1809.0              > 0   [K]
material.latent_heat                   float      1.944e9             >= 0  [J m-3]
material.k_solid_temperature           list[float] IRON_K_SOLID T     increasing [K]
material.k_solid                       list[float] IRON_K_SOLID k     > 0, same length [W m-1 K-1]
material.k_liquid_temperature          list[float] IRON_K_LIQUID T    increasing [K]
material.k_liquid                      list[float] IRON_K_LIQUID k    > 0, same length
surface.emissivity                     float      0.4                 0..1
surface.heat_transfer_coefficient      float      10.0                >= 0  [W m-2 K-1]
surface.ambient_temperature            float      300.0               > 0   [K]
surface.n_sides                        int        4                   >= 1 (Eq. 12 N_s; 4 in 2-D)
surface.area_model                     str        "eq12"              "eq12" | "eq12_flat_calibrated"
surface.evaporation                    str        "none" (paper)      "none" | "langmuir"
surface.boiling_temperature            float      3134.0              > 0   [K] (normal boiling point)
surface.vaporization_heat              float      6.088e6             > 0   [J kg-1]
surface.molar_mass                     float      0.055845            > 0   [kg mol-1]
surface.boiling_pressure               float      101325.0            > 0   [Pa] (p_sat at T_b)
numerics.end_time                      float [s]  1.0                 > 0
numerics.dt_max                        float [s]  5.0e-6              > 0 (Table 5 step, a ceiling)
numerics.safety_factor                 float      0.5                 (0, 1]
numerics.re_laplacian                  float [l0] 3.1                 > 1 (Laplacian radius / l0)
numerics.re_number_density             float [l0] 2.1                 > 1 (number density / l0)
output.snapshot_interval               float [s]  0.05                > 0
output.metrics_interval                float [s]  1.0e-3              > 0
output.checkpoint_interval             float [s]  0.05                > 0 (simulated time between checkpoints)
flow.viscosity_model                   str        "assael2006"        "assael2006" | "constant"
flow.viscosity                         float      6.0e-3              > 0   [Pa s] (constant model)
flow.thermal_expansion                 float      1.3e-4              >= 0  [K-1] (Boussinesq)
flow.gravity                           float      9.81                >= 0  [m s-2]
flow.courant                           float      0.2                 (0, 1]
flow.ppe_rtol                          float      1.0e-6              (0, 1)
flow.mushy_constant                    float      1.0e7               >= 0  [kg m-3 s-1] (Carman–Kozeny)
surface_forces.law                     str        "paper_table5"      "paper_table5" | "linear" | "sahoo1988"
surface_forces.sign                    float      -1.0                -1 | +1 (paper_table5: sign of dσ/dT)
surface_forces.sigma_m                 float      1.943               > 0   [N m-1] (linear)
surface_forces.dsigma_dT               float      -4.3e-4             [N m-1 K-1] (linear)
surface_forces.sulfur_wt_pct           float      0.02                >= 0  [wt%] (sahoo1988)
surface_forces.delta_s                 float      1.656               >= 0  (Eq. 20; paper 0.4)
surface_forces.delta_m                 float      0.4                 >= 0  (Eq. 21)
surface_forces.contact_angle_deg       float      90.0                [0, 180] (wall particles only)
surface_forces.tangential_traction     str        "viscous_layer"     "viscous_layer" | "outermost" (paper)
surface_forces.sin_min                 float      0.5                 (0, 1]  (Eq. 20 sin θ bound; 1: string tension)
surface_forces.load_particles          str        "outermost"         "outermost" | "top_surface" (Marangoni + arc loads)
arc_forces.shear_model                 str        "traction"          "traction" | "eq25" | "none"
arc_forces.pressure_particles          str        "traction"          "traction" | "surface" | "outermost"
arc_forces.gas_viscosity               float      2.6e-4              > 0   [Pa s] (Eq. 25 μ_gas)
arc_forces.pressure_scale              float      1.0                 >= 0
arc_forces.shear_scale                 float      1.0                 >= 0
=====================================  =========  ==================  ===========================

The ``flow``, ``surface_forces`` and ``arc_forces`` sections are read in flow mode only
(see :mod:`pool.scheme.weld`, :mod:`pool.physics.arc_forces`).

Cited defaults: emissivity 0.4 is a typical total hemispherical emissivity for a molten
iron/steel weld-pool surface (the value range 0.3–0.45 appears in weld-pool models; the
paper gives none for Table 5 and used 0.9 for an oxidised stainless plate in Table 2); the
radiated power is below 1 % of the arc power here, so the choice is not critical.
Heat-transfer coefficient 10 W m-2 K-1 is free convection to still air (Incropera & DeWitt,
Table 1.1: 2–25 W m-2 K-1 for free convection of gases). Ambient 300 K is the paper's T_a.

``surface.evaporation``: "none" is the paper's model (its §2.2 states that the
vaporisation heat loss is not considered); "langmuir" adds the Hertz–Knudsen–Langmuir
evaporation heat loss of :func:`pool.physics.thermal.evaporation_loss` (a heat sink only: no recoil
pressure). Iron defaults: normal boiling point 3134 K (CRC Handbook of Chemistry and
Physics) and heat of vaporisation 340 kJ mol-1 (compilations give 340–350 kJ mol-1 at the
boiling point), i.e. 6.088e6 J kg-1 with M = 55.845 g mol-1; held constant, so the vapour
pressure is exact at T_b and the Clausius–Clapeyron approximation below it.

``plate.position_jitter``: each particle of the plate starts displaced from its lattice site
by independent uniform offsets in [−a, a]·r0 in x and y (a = ``position_jitter``), drawn from
NumPy's PCG64 stream seeded with ``plate.seed``. 0 (default) is the exact lattice. The flow
mode is chaotic at the particle scale (docs/model.md W11), so one run is one sample:
a set of cases that differ only in the seed of a jitter far below any physical length (the
ensemble workflow, ``configs/ensemble.yaml``, uses a = 1e-4, i.e. 15 nm at r0 = 0.15 mm)
measures the spread of the prediction. In conduction mode the jitter changes the result by
O(a) only (tested).

``surface.area_model``: "eq12" is the paper's number-density area as printed; with
r_e = 2.1 l0 it gives a flat face 1.327 times its geometric area (see
:func:`pool.physics.thermal.flat_face_area`). "eq12_flat_calibrated" divides Eq. 12 by that factor.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from coupling.config import ConfigError

from ..physics.materials import IRON_K_LIQUID, IRON_K_SOLID, Material, PropertyTable


AREA_MODELS = ("eq12", "eq12_flat_calibrated")
EVAPORATION_MODELS = ("none", "langmuir")


def _check(cond: bool, key: str, msg: str):
    if not cond:
        raise ConfigError(f"{key}: {msg}")


def _num(v, key):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConfigError(f"{key}: expected a number, got {v!r}")
    v = float(v)
    _check(math.isfinite(v), key, f"must be finite, got {v}")
    return v


def _int(v, key):
    if isinstance(v, bool) or not (isinstance(v, int) or (isinstance(v, float) and v.is_integer())):
        raise ConfigError(f"{key}: expected an integer, got {v!r}")
    return int(v)


@dataclass(frozen=True)
class PlateConfig:
    nx: int = 121
    ny: int = 41
    spacing: float = 1.5e-4
    initial_temperature: float = 300.0
    position_jitter: float = 0.0
    seed: int = 0

    def validate(self, p="plate"):
        _check(self.nx >= 3, f"{p}.nx", f"must be >= 3, got {self.nx}")
        _check(self.ny >= 3, f"{p}.ny", f"must be >= 3, got {self.ny}")
        _check(self.spacing > 0, f"{p}.spacing", f"must be > 0, got {self.spacing}")
        _check(self.initial_temperature > 0, f"{p}.initial_temperature",
               f"must be > 0 K, got {self.initial_temperature}")
        _check(0.0 <= self.position_jitter <= 0.1, f"{p}.position_jitter",
               f"must be in [0, 0.1] (a fraction of the spacing), got {self.position_jitter}")
        _check(self.seed >= 0, f"{p}.seed", f"must be >= 0, got {self.seed}")

    @property
    def width(self) -> float:
        return self.nx * self.spacing

    @property
    def thickness(self) -> float:
        return self.ny * self.spacing


@dataclass(frozen=True)
class MaterialConfig:
    name: str = "iron_table5"
    density: float = 7000.0
    cp_solid: float = 450.0
    cp_liquid: float = 795.0
    melting_temperature: float = 1809.0
    latent_heat: float = 1.944e9
    k_solid_temperature: tuple = tuple(IRON_K_SOLID[0])
    k_solid: tuple = tuple(IRON_K_SOLID[1])
    k_liquid_temperature: tuple = tuple(IRON_K_LIQUID[0])
    k_liquid: tuple = tuple(IRON_K_LIQUID[1])

    def validate(self, p="material"):
        for key in ("density", "cp_solid", "cp_liquid", "melting_temperature"):
            _check(getattr(self, key) > 0, f"{p}.{key}", f"must be > 0, got {getattr(self, key)}")
        _check(self.latent_heat >= 0, f"{p}.latent_heat", f"must be >= 0, got {self.latent_heat}")
        for ph in ("solid", "liquid"):
            t = getattr(self, f"k_{ph}_temperature")
            k = getattr(self, f"k_{ph}")
            _check(len(t) >= 1, f"{p}.k_{ph}_temperature", "must not be empty")
            _check(len(t) == len(k), f"{p}.k_{ph}",
                   f"has {len(k)} values but k_{ph}_temperature has {len(t)}")
            _check(all(b > a for a, b in zip(t, t[1:])), f"{p}.k_{ph}_temperature",
                   "must be strictly increasing")
            _check(all(v > 0 for v in k), f"{p}.k_{ph}", "values must be > 0")

    def build(self) -> Material:
        return Material(
            name=self.name, density=self.density, cp_solid=self.cp_solid,
            cp_liquid=self.cp_liquid, melting_temperature=self.melting_temperature,
            latent_heat=self.latent_heat,
            k_solid=PropertyTable.from_pairs((self.k_solid_temperature, self.k_solid)),
            k_liquid=PropertyTable.from_pairs((self.k_liquid_temperature, self.k_liquid)),
        )


@dataclass(frozen=True)
class SurfaceConfig:
    emissivity: float = 0.4
    heat_transfer_coefficient: float = 10.0
    ambient_temperature: float = 300.0
    n_sides: int = 4
    area_model: str = "eq12"
    evaporation: str = "none"
    boiling_temperature: float = 3134.0
    vaporization_heat: float = 6.088e6
    molar_mass: float = 0.055845
    boiling_pressure: float = 101325.0

    def validate(self, p="surface"):
        _check(0.0 <= self.emissivity <= 1.0, f"{p}.emissivity", f"must be in [0, 1], got {self.emissivity}")
        _check(self.heat_transfer_coefficient >= 0, f"{p}.heat_transfer_coefficient",
               f"must be >= 0, got {self.heat_transfer_coefficient}")
        _check(self.ambient_temperature > 0, f"{p}.ambient_temperature",
               f"must be > 0 K, got {self.ambient_temperature}")
        _check(self.n_sides >= 1, f"{p}.n_sides", f"must be >= 1, got {self.n_sides}")
        _check(self.area_model in AREA_MODELS, f"{p}.area_model",
               f"must be one of {list(AREA_MODELS)}, got {self.area_model!r}")
        _check(self.evaporation in EVAPORATION_MODELS, f"{p}.evaporation",
               f"must be one of {list(EVAPORATION_MODELS)}, got {self.evaporation!r}")
        for key in ("boiling_temperature", "vaporization_heat", "molar_mass", "boiling_pressure"):
            _check(getattr(self, key) > 0, f"{p}.{key}", f"must be > 0, got {getattr(self, key)}")

    def evaporation_parameters(self):
        """[T_b, p_b, L_v, M] for :func:`pool.physics.thermal.evaporation_loss` (L_v = 0: off)."""
        on = self.evaporation == "langmuir"
        return [self.boiling_temperature, self.boiling_pressure,
                self.vaporization_heat if on else 0.0, self.molar_mass]


@dataclass(frozen=True)
class NumericsConfig:
    end_time: float = 1.0
    dt_max: float = 5.0e-6
    safety_factor: float = 0.5
    re_laplacian: float = 3.1
    re_number_density: float = 2.1

    def validate(self, p="numerics"):
        _check(self.end_time > 0, f"{p}.end_time", f"must be > 0, got {self.end_time}")
        _check(self.dt_max > 0, f"{p}.dt_max", f"must be > 0, got {self.dt_max}")
        _check(0 < self.safety_factor <= 1, f"{p}.safety_factor",
               f"must be in (0, 1], got {self.safety_factor}")
        _check(self.re_laplacian > 1, f"{p}.re_laplacian", f"must be > 1 (units of l0), got {self.re_laplacian}")
        _check(self.re_number_density > 1, f"{p}.re_number_density",
               f"must be > 1 (units of l0), got {self.re_number_density}")


@dataclass(frozen=True)
class OutputConfig:
    snapshot_interval: float = 0.05
    metrics_interval: float = 1.0e-3
    checkpoint_interval: float = 0.05

    def validate(self, p="output"):
        _check(self.snapshot_interval > 0, f"{p}.snapshot_interval", f"must be > 0, got {self.snapshot_interval}")
        _check(self.metrics_interval > 0, f"{p}.metrics_interval", f"must be > 0, got {self.metrics_interval}")
        _check(self.checkpoint_interval > 0, f"{p}.checkpoint_interval",
               f"must be > 0, got {self.checkpoint_interval}")


VISCOSITY_MODELS = ("assael2006", "constant")
SIGMA_LAWS = ("paper_table5", "linear", "sahoo1988")
SHEAR_MODELS = ("traction", "eq25", "none")
PRESSURE_PARTICLES = ("surface", "outermost", "traction")
TANGENTIAL_TRACTIONS = ("viscous_layer", "outermost")
LOAD_PARTICLES = ("outermost", "top_surface")


@dataclass(frozen=True)
class FlowConfig:
    """Melt flow of ``mode = "flow"`` (pool.scheme.weld). SI units.

    viscosity_model "assael2006": μ(T) of liquid iron, log10(μ/mPa s) = −0.7209 + 2694.95/T
    (Assael et al. 2006, benchmarks.md), evaluated at max(T, T_m); "constant": ``viscosity``.
    thermal_expansion β [K-1] of the Boussinesq buoyancy −β (T − T_m) g: 1.3e-4 from the
    liquid-iron density line of Assael et al. 2006, ρ ≈ 7035 − 0.926 (T − T_m) kg m-3
    (approx.). courant: Courant number of the adaptive step. ppe_rtol: PPE relative
    tolerance. mushy_constant C [kg m-3 s-1]: Carman–Kozeny drag of the mushy zone,
    −(C/ρ)(1 − f)²/(f³ + 1e-3) u (Voller & Prakash 1987; weld-pool models use 1e6–1e8;
    0 switches it off). band: not a key — the flow step runs on the liquid plus two neighbour shells
    of solid (see pool.scheme.weld).
    """
    viscosity_model: str = "assael2006"
    viscosity: float = 6.0e-3
    thermal_expansion: float = 1.3e-4
    gravity: float = 9.81
    courant: float = 0.2
    ppe_rtol: float = 1.0e-6
    mushy_constant: float = 1.0e7

    def dynamic_viscosity(self, T, melting_temperature: float):
        """μ(T) [Pa s] of this section at temperatures ``T`` [K] (float64 array), shared by both pool models."""
        from ..physics.materials import liquid_iron_viscosity

        T = np.ascontiguousarray(T, dtype=np.float64)
        if self.viscosity_model == "assael2006":
            return liquid_iron_viscosity(T, melting_temperature)
        return np.full(T.shape, self.viscosity)

    def validate(self, p="flow"):
        _check(self.viscosity_model in VISCOSITY_MODELS, f"{p}.viscosity_model",
               f"must be one of {list(VISCOSITY_MODELS)}, got {self.viscosity_model!r}")
        _check(self.viscosity > 0, f"{p}.viscosity", f"must be > 0 Pa s, got {self.viscosity}")
        _check(self.thermal_expansion >= 0, f"{p}.thermal_expansion",
               f"must be >= 0 K-1, got {self.thermal_expansion}")
        _check(self.gravity >= 0, f"{p}.gravity", f"must be >= 0 m s-2, got {self.gravity}")
        _check(0 < self.courant <= 1, f"{p}.courant", f"must be in (0, 1], got {self.courant}")
        _check(0 < self.ppe_rtol < 1, f"{p}.ppe_rtol", f"must be in (0, 1), got {self.ppe_rtol}")
        _check(self.mushy_constant >= 0, f"{p}.mushy_constant",
               f"must be >= 0 kg m-3 s-1, got {self.mushy_constant}")


SURFACE_MODELS = ("continuum", "paper")


@dataclass(frozen=True)
class SurfaceForcesConfig:
    """Surface tension, Marangoni force and wettability of the melt.

    model: "paper" (default): the potential model of Eqs. 16–22 on the outermost particles
    of the liquid body (the keys below from delta_s on). "continuum": the continuum surface
    force of Brackbill, Kothe & Zemach (1992) on the interface band of a smoothed colour
    function (pool.numerics.interface, pool.scheme.surface): surface tension σκn̂δ_s,
    Marangoni stress (I − n̂n̂)·∇σ δ_s, arc pressure and shear as tractions through the same
    δ_s, on every particle of the band in the liquid body (delta_s, delta_m > 0 switch its
    terms on). Not the default: on the Table 5 case it ejects liquid (docs/model.md, S10).

    law: σ(T) law (pool.physics.surface_tension_laws): "paper_table5" σ = sign·0.49e-3·T + 2.625
    (``sign`` −1: pure iron, dσ/dT < 0; +1: the paper's positive comparison case),
    "linear" σ = sigma_m + dsigma_dT (T − T_m), "sahoo1988" Fe–S with ``sulfur_wt_pct``.
    delta_s, delta_m: the correction constants of Eqs. 20 and 21 (0 switches the force off).
    delta_m = 0.4 is the paper's (with the neighbour sum of pool.physics.marangoni it gives the
    Marangoni stress to 5 %). delta_s defaults to the consistent value δ_s* = 1.656 for
    r_e = 3.1 l0 (pool.physics.surface_tension.consistent_delta_s: Eq. 20 then gives σκ), not the
    paper's 0.4, which gives 0.24 σκ: with 0.4 the 2-D pool surface does not hold against
    the arc pressure (~870 Pa on the axis for the 200 A arcs) and a crater forms (measured;
    docs/model.md S2).
    contact_angle_deg: liquid–wall contact angle for WALL/DUMMY particles (the Table 5 plate
    has none: solid iron is the same substance and is wetted through C_LL).
    tangential_traction: where the tangential surface loads (Marangoni force, arc shear) act —
    "viscous_layer" (default): each outermost particle's load is shared with the layers
    below it as the boundary term of the viscous Laplacian
    (pool.numerics.viscosity.surface_traction_acceleration; same total force; the thermocapillary
    layer's surface velocity 1.065 instead of 1.150 τh/(4μ) at h = 12 l0), "outermost": on
    the outermost particles alone, as the paper applies Eq. 21.
    sin_min: lower bound of sin θ_i in Eq. 20's gain δ_s cos θ / sin³ θ (default 0.5): a
    sharp corner of the surface gets up to 8 times the string tension 2σ cos θ of its two
    chords. 1.0: the gain is δ_s cos θ, so with δ_s* an outermost particle gets at most the
    string tension 2σ cos θ ≤ 2σ; on a weakly curved surface (cos θ ≈ l0/2R) the two agree to
    (l0/2R)². Measured on the weld pool (docs/model.md S5):
    1.0 makes the negative pool flow faster outward and spread wider with fewer detached
    particles, but weakens the positive pool's inward flow, so it is not the default.
    load_particles: which liquid particles carry the Marangoni force and the arc loads
    (pressure, shear) — "outermost" (default, the paper's reading: the outermost particles
    of Eq. 20's test) or "top_surface": those and every top-surface particle the arc heats
    (pool.physics.thermal.top_surface_among), so that the loaded surface is the heated one; Eq. 20
    stays on the outermost particles. On a ragged pool surface the outermost test misses
    particles in notches: in the default workflow only 4-13 % of the heated liquid surface
    carries the loads (surface_load_coverage); with "top_surface" 67-71 % (docs/model.md
    R3).
    """
    law: str = "paper_table5"
    sign: float = -1.0
    sigma_m: float = 1.943
    dsigma_dT: float = -4.3e-4
    sulfur_wt_pct: float = 0.02
    delta_s: float = 1.656
    delta_m: float = 0.4
    contact_angle_deg: float = 90.0
    tangential_traction: str = "viscous_layer"
    sin_min: float = 0.5
    load_particles: str = "outermost"
    model: str = "paper"

    def build_law(self, melting_temperature: float):
        """The σ(T) law of this section (:mod:`pool.physics.surface_tension_laws`), shared by both pool models."""
        from ..physics.surface_tension_laws import make_law

        if self.law == "paper_table5":
            return make_law("paper_table5", sign=self.sign)
        if self.law == "linear":
            return make_law("linear", sigma_m=self.sigma_m, dsigma_dT_value=self.dsigma_dT,
                            T_m=melting_temperature)
        return make_law("sahoo1988", sulfur_wt_pct=self.sulfur_wt_pct)

    def validate(self, p="surface_forces"):
        _check(self.law in SIGMA_LAWS, f"{p}.law", f"must be one of {list(SIGMA_LAWS)}, got {self.law!r}")
        _check(self.sign in (-1.0, 1.0), f"{p}.sign", f"must be -1 or +1, got {self.sign}")
        _check(self.sigma_m > 0, f"{p}.sigma_m", f"must be > 0 N m-1, got {self.sigma_m}")
        _check(self.sulfur_wt_pct >= 0, f"{p}.sulfur_wt_pct", f"must be >= 0, got {self.sulfur_wt_pct}")
        _check(self.delta_s >= 0, f"{p}.delta_s", f"must be >= 0, got {self.delta_s}")
        _check(self.delta_m >= 0, f"{p}.delta_m", f"must be >= 0, got {self.delta_m}")
        _check(0 <= self.contact_angle_deg <= 180, f"{p}.contact_angle_deg",
               f"must be in [0, 180], got {self.contact_angle_deg}")
        _check(self.tangential_traction in TANGENTIAL_TRACTIONS, f"{p}.tangential_traction",
               f"must be one of {list(TANGENTIAL_TRACTIONS)}, got {self.tangential_traction!r}")
        _check(self.load_particles in LOAD_PARTICLES, f"{p}.load_particles",
               f"must be one of {list(LOAD_PARTICLES)}, got {self.load_particles!r}")
        _check(0 < self.sin_min <= 1, f"{p}.sin_min", f"must be in (0, 1], got {self.sin_min}")
        _check(self.model in SURFACE_MODELS, f"{p}.model",
               f"must be one of {list(SURFACE_MODELS)}, got {self.model!r}")


@dataclass(frozen=True)
class ArcForcesConfig:
    """Arc pressure and shear on the outermost surface particles (paper §2.4, pool.physics.arc_forces).

    shear_model: "traction" (default: the arc file's anode shear stress τ(r) as a surface
    traction τ/(ρ l0)), "eq25" (the paper's virtual velocity, Eq. 25, from the arc velocity
    field; needs a full-field arc file), "none". pressure_particles: how the arc pressure
    p_arc(x) enters — "traction" (default: Dirichlet 0 on every free-surface particle and the
    arc pressure as the equivalent normal surface load p_arc/(ρ l0) on the outermost loaded
    particles), "outermost" (the paper's §2.4 literally: p_arc as the PPE Dirichlet value of
    the outermost particles only, every other surface particle 0) or "surface" (p_arc as the
    Dirichlet value of every free-surface particle on the arc side); pool.physics.arc_forces says
    why the Dirichlet forms lift the liquid. gas_viscosity: μ_gas = ρ_gas ν_gas [Pa s] of
    Eq. 25; default 2.6e-4 Pa s, argon LTE near 10 000 K (shared/data/argon_lte_1atm.csv:
    2.63e-4 at 9 900 K). pressure_scale, shear_scale: factors on the arc pressure and shear
    (1 = as computed by the arc; 0 switches a load off).
    """
    shear_model: str = "traction"
    pressure_particles: str = "traction"
    gas_viscosity: float = 2.6e-4
    pressure_scale: float = 1.0
    shear_scale: float = 1.0

    def validate(self, p="arc_forces"):
        _check(self.shear_model in SHEAR_MODELS, f"{p}.shear_model",
               f"must be one of {list(SHEAR_MODELS)}, got {self.shear_model!r}")
        _check(self.pressure_particles in PRESSURE_PARTICLES, f"{p}.pressure_particles",
               f"must be one of {list(PRESSURE_PARTICLES)}, got {self.pressure_particles!r}")
        _check(self.gas_viscosity > 0, f"{p}.gas_viscosity", f"must be > 0 Pa s, got {self.gas_viscosity}")
        _check(self.pressure_scale >= 0, f"{p}.pressure_scale", f"must be >= 0, got {self.pressure_scale}")
        _check(self.shear_scale >= 0, f"{p}.shear_scale", f"must be >= 0, got {self.shear_scale}")


FEM_GEOMETRIES = ("axisymmetric", "planar")


@dataclass(frozen=True)
class FemConfig:
    """The Eulerian FEM pool (``model = "fem"``, :mod:`pool.fem`). SI units.

    geometry: "axisymmetric" (a disc of ``radius`` under the arc axis, the spot weld's real
    geometry, q(r)) or "planar" (the MPS plate's cross-section, plate.nx · plate.spacing wide,
    q(|x|) per metre of depth; solved on the half x ≥ 0 with a symmetry plane on the arc
    axis). The thickness is plate.ny · plate.spacing in both. Mesh: ``n_radial`` × ``n_depth``
    cells (two triangles each), uniform cells of ``radial_cell`` out to ``uniform_radius``
    (where the pool is), geometric growth beyond; in depth geometric growth from
    ``first_depth_cell`` at the top surface, to the bottom when ``uniform_depth`` is 0, else
    by the factor ``depth_growth`` up to ``radial_cell`` down to ``uniform_depth`` [m] (the
    pool's depth resolved as finely as its radius) and geometrically beyond
    (:func:`pool.fem.mesh.zoned_points`). Step control (:mod:`pool.fem.solver`):
    ``dt_initial``, ``dt_max``, ``rtol`` (local error tolerance relative to the temperature
    range and the velocity scale), ``velocity_floor`` [m s-1] (the smallest velocity scale of
    that control). ``lattice_spacing``: the regular output lattice of pool.nc. ``lorentz``
    (axisymmetric only): the Lorentz force J×B of the arc file's anode current entering the
    plate (:mod:`pool.fem.lorentz`), with the steel's ``electrical_conductivity`` [S m-1]
    (7.7e5, Kou & Sun 1985; the force does not depend on it, the potential does).
    """
    geometry: str = "axisymmetric"
    radius: float = 9.0e-3
    n_radial: int = 24
    n_depth: int = 14
    radial_cell: float = 3.0e-4
    uniform_radius: float = 6.0e-3
    first_depth_cell: float = 8.0e-5
    uniform_depth: float = 0.0
    depth_growth: float = 1.2
    dt_initial: float = 1.0e-4
    dt_max: float = 5.0e-3
    rtol: float = 2.0e-2
    velocity_floor: float = 1.0e-3
    lattice_spacing: float = 1.0e-4
    lorentz: bool = False
    electrical_conductivity: float = 7.7e5

    def validate(self, p="fem"):
        _check(self.geometry in FEM_GEOMETRIES, f"{p}.geometry",
               f"must be one of {list(FEM_GEOMETRIES)}, got {self.geometry!r}")
        _check(isinstance(self.lorentz, bool), f"{p}.lorentz", f"must be true or false, got {self.lorentz!r}")
        _check(not (self.lorentz and self.geometry != "axisymmetric"), f"{p}.lorentz",
               "the Lorentz force needs the axisymmetric geometry (the arc current enters a disc)")
        for key in ("radius", "radial_cell", "first_depth_cell", "dt_initial", "dt_max", "rtol",
                    "velocity_floor", "lattice_spacing", "electrical_conductivity"):
            _check(getattr(self, key) > 0, f"{p}.{key}", f"must be > 0, got {getattr(self, key)}")
        _check(self.uniform_radius >= 0, f"{p}.uniform_radius", f"must be >= 0, got {self.uniform_radius}")
        _check(self.uniform_depth >= 0, f"{p}.uniform_depth", f"must be >= 0, got {self.uniform_depth}")
        _check(1.0 <= self.depth_growth <= 2.0, f"{p}.depth_growth", f"must be in [1, 2], got {self.depth_growth}")
        _check(self.n_radial >= 2, f"{p}.n_radial", f"must be >= 2, got {self.n_radial}")
        _check(self.n_depth >= 2, f"{p}.n_depth", f"must be >= 2, got {self.n_depth}")
        _check(self.dt_initial <= self.dt_max, f"{p}.dt_initial", "must not exceed dt_max")
        _check(self.rtol < 1, f"{p}.rtol", f"must be < 1, got {self.rtol}")


_SECTIONS = {"plate": PlateConfig, "material": MaterialConfig, "surface": SurfaceConfig,
             "numerics": NumericsConfig, "output": OutputConfig, "flow": FlowConfig,
             "surface_forces": SurfaceForcesConfig, "arc_forces": ArcForcesConfig, "fem": FemConfig}
MODES = ("conduction", "flow")
MODELS = ("mps", "fem")


@dataclass(frozen=True)
class PoolCase:
    mode: str = "conduction"
    model: str = "mps"
    plate: PlateConfig = field(default_factory=PlateConfig)
    material: MaterialConfig = field(default_factory=MaterialConfig)
    surface: SurfaceConfig = field(default_factory=SurfaceConfig)
    numerics: NumericsConfig = field(default_factory=NumericsConfig)
    output: OutputConfig = field(default_factory=OutputConfig)
    flow: FlowConfig = field(default_factory=FlowConfig)
    surface_forces: SurfaceForcesConfig = field(default_factory=SurfaceForcesConfig)
    arc_forces: ArcForcesConfig = field(default_factory=ArcForcesConfig)
    fem: FemConfig = field(default_factory=FemConfig)

    def validate(self):
        _check(self.mode in MODES, "mode", f"must be one of {list(MODES)}, got {self.mode!r}")
        _check(self.model in MODELS, "model", f"must be one of {list(MODELS)}, got {self.model!r}")
        for name in _SECTIONS:
            getattr(self, name).validate(name)
        _check(not (self.surface_forces.model == "continuum"
                    and self.arc_forces.shear_model == "eq25"), "arc_forces.shear_model",
               "'eq25' (the paper's virtual velocity) goes with surface_forces.model 'paper'; the "
               "continuum model takes the arc shear as a traction ('traction')")
        return self

    @classmethod
    def from_dict(cls, d: dict[str, Any] | None) -> "PoolCase":
        d = {} if d is None else d
        if not isinstance(d, dict):
            raise ConfigError(f"pool case: expected a mapping, got {type(d).__name__}")
        unknown = set(d) - {"mode", "model", *_SECTIONS}
        if unknown:
            raise ConfigError(f"{sorted(unknown)[0]}: unknown key (allowed: mode, model, "
                              f"{', '.join(_SECTIONS)})")
        kw = {}
        for key in ("mode", "model"):
            if key in d:
                if not isinstance(d[key], str):
                    raise ConfigError(f"{key}: expected a string, got {d[key]!r}")
                kw[key] = d[key]
        for name, klass in _SECTIONS.items():
            if name in d:
                kw[name] = _section_from_dict(klass, d[name], name)
        return cls(**kw).validate()

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


def _section_from_dict(klass, d, prefix):
    if not isinstance(d, dict):
        raise ConfigError(f"{prefix}: expected a mapping, got {d!r}")
    fs = {f.name: f for f in fields(klass)}
    unknown = set(d) - set(fs)
    if unknown:
        raise ConfigError(f"{prefix}.{sorted(unknown)[0]}: unknown key (allowed: {', '.join(fs)})")
    kw = {}
    defaults = klass()
    for k, v in d.items():
        key = f"{prefix}.{k}"
        dv = getattr(defaults, k)
        if isinstance(dv, bool):
            if not isinstance(v, bool):
                raise ConfigError(f"{key}: expected true or false, got {v!r}")
            kw[k] = v
        elif isinstance(dv, str):
            if not isinstance(v, str):
                raise ConfigError(f"{key}: expected a string, got {v!r}")
            kw[k] = v
        elif isinstance(dv, int):
            kw[k] = _int(v, key)
        elif isinstance(dv, float):
            kw[k] = _num(v, key)
        elif isinstance(dv, tuple):
            if not isinstance(v, (list, tuple)):
                raise ConfigError(f"{key}: expected a list of numbers, got {v!r}")
            kw[k] = tuple(_num(x, f"{key}[{i}]") for i, x in enumerate(v))
        else:  # pragma: no cover
            raise ConfigError(f"{key}: unsupported type")
    return klass(**kw)
