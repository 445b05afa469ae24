# JSON schema (draft 2020-12, written in YAML) of arcpool workflow configs.
# Validated by the Snakefile (snakemake.utils.validate) and by the stage CLIs
# (python -m arc, python -m pool), so a bad key fails before any compute.
$schema: "https://json-schema.org/draft/2020-12/schema"
title: arcpool workflow configuration
type: object
additionalProperties: false
required: [arc_cases, pool_cases, runs]
properties:
  results_dir:
    type: string
    default: results
    description: folder that receives every output
  numba_threads:
    type: integer
    minimum: 1
    default: 1
    description: "NUMBA_NUM_THREADS given to the pool stage (capped by the rule's threads); 1: the pool's kernels are serial (one particle set per core), so with --cores 2 two pool runs go side by side"
  arc_cases:
    type: object
    description: "named arc cases (stage 1); a run refers to one by its name"
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
    additionalProperties: {$ref: "#/$defs/arc_case"}
  pool_cases:
    type: object
    description: "named pool cases (stage 2); a run refers to one by its name"
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
    additionalProperties: {$ref: "#/$defs/pool_case"}
  runs:
    type: array
    description: "the workflow's runs: which arc case heats which pool case"
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [arc, pool]
      properties:
        arc: {type: string, description: name of an arc case}
        pool: {type: string, description: name of a pool case}
  ensembles:
    type: object
    additionalProperties: false
    required: [groups]
    description: "optional: groups of pool cases that differ only in plate.seed; the ensemble rule writes their statistics (pool.post.ensemble)"
    properties:
      reference:
        type: string
        description: "a deterministic pool case (e.g. the conduction pool) every group is compared with"
      groups:
        type: object
        description: "named groups of pool cases, one entry per group"
        minProperties: 1
        propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
        additionalProperties:
          type: array
          description: "the group's pool cases (they differ only in plate.seed)"
          minItems: 2
          uniqueItems: true
          items: {type: string}
$defs:
  arc_case:
    type: object
    additionalProperties: false
    required: [model, current_A, arc_length_m]
    properties:
      model: {enum: [gaussian, fem], description: "arc model: Gaussian surface model or the FEM LTE arc"}
      current_A: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "arc current [A]"}
      arc_length_m: {type: number, exclusiveMinimum: 0, maximum: 0.05, description: "cathode tip to anode [m]"}
      cathode_tip_angle_deg: {type: number, exclusiveMinimum: 0, maximum: 180, default: 60.0, description: "cone angle of the tungsten cathode tip [deg]"}
      gas_flow_lpm: {type: number, minimum: 0, maximum: 100, default: 10.0, description: "shielding gas flow [L/min]"}
      gas: {enum: [argon], default: argon, description: "shielding gas"}
      gaussian: {$ref: "#/$defs/gaussian_options"}
      fem: {$ref: "#/$defs/fem_options"}
  gaussian_options:
    type: object
    additionalProperties: false
    description: options of the Gaussian surface arc (arc/gaussian.py GaussianArcParams; every key optional, defaults for 200 A / 5 mm argon)
    properties:
      voltage_V: {type: number, exclusiveMinimum: 0, maximum: 100, description: "arc voltage V [V]; the heat input is efficiency * V * I"}
      efficiency: {type: number, exclusiveMinimum: 0, maximum: 1, description: "arc efficiency eta [1]"}
      heat_flux_radius_m: {type: number, exclusiveMinimum: 0, maximum: 0.05, description: "standard deviation sigma_q of the Gaussian heat flux [m]"}
      current_radius_m: {type: number, exclusiveMinimum: 0, maximum: 0.05, description: "standard deviation sigma_j of the Gaussian current density [m]"}
      pressure_max_Pa: {type: number, exclusiveMinimum: 0, maximum: 1.0e+5, description: "arc pressure on the axis [Pa]"}
      pressure_radius_m: {type: number, exclusiveMinimum: 0, maximum: 0.05, description: "standard deviation sigma_p of the Gaussian arc pressure [m]"}
      shear_max_Pa: {type: number, minimum: 0, maximum: 1.0e+4, description: "largest anode shear stress, reached at r = shear_radius_m [Pa]"}
      shear_radius_m: {type: number, exclusiveMinimum: 0, maximum: 0.05, description: "radius sigma_tau of the largest shear stress [m]"}
      r_max_m: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "radial extent of the written anode profiles [m]"}
      n_r: {type: integer, minimum: 3, maximum: 100000, description: "number of radial points of the profiles"}
  fem_options:
    type: object
    additionalProperties: false
    description: options of the FEM LTE arc (arc/fem/settings.py FemArcSettings; every key optional)
    properties:
      cathode_spot_current_density_A_m2: {type: number, minimum: 1.0e+7, maximum: 5.0e+8, default: 6.5e+7}
      cathode_spot: {enum: [projected_disc, cone_area, flat_tip], default: flat_tip, description: "cathode spot shape: flat_tip (cone truncated by the spot disc r_c = sqrt(I/(pi J_c)) carrying J_c axially), projected_disc (axial J_c over the sharp cone within r < r_c), cone_area (normal J_c over the cone area I/J_c next to the sharp tip)"}
      electrode_layer_thickness_m: {type: number, minimum: 1.0e-5, maximum: 1.0e-3, default: 1.0e-4, description: "near-electrode layer in which sigma is taken at the layer-edge temperature [m]"}
      cathode_temperature_K: {type: number, minimum: 2000, maximum: 4000, default: 3000}
      anode_temperature_K: {type: number, minimum: 300, maximum: 3000, default: 1000}
      anode_work_function_V: {type: number, minimum: 3, maximum: 6, default: 4.5}
      cathode_radius_m: {type: number, minimum: 5.0e-4, maximum: 5.0e-3, default: 1.6e-3}
      nozzle_radius_m: {type: number, minimum: 1.0e-3, maximum: 0.02, default: 5.0e-3}
      domain_radius_m: {type: number, minimum: 0.01, maximum: 0.04, default: 0.012}
      cathode_length_m: {type: number, minimum: 1.0e-3, maximum: 0.02, default: 4.0e-3}
      mesh_factor: {type: number, minimum: 0.25, maximum: 4, default: 1.0}
      max_iterations: {type: integer, minimum: 10, maximum: 5000, default: 600}
      tolerance: {type: number, minimum: 1.0e-10, maximum: 1.0e-3, default: 1.0e-5}
      relaxation: {type: number, minimum: 0.05, maximum: 1, default: 0.6}
      pseudo_dt_s: {type: number, minimum: 1.0e-8, maximum: 1, default: 0.1}
      cfl: {type: number, minimum: 0.5, maximum: 1000, default: 10}
      pseudo_dt_energy_s: {type: number, minimum: 1.0e-8, maximum: 1, default: 0.1}
      flow: {type: boolean, default: true}
      lattice_spacing_m: {type: number, minimum: 1.0e-5, maximum: 1.0e-3, default: 1.0e-4}
      lattice_r_max_m: {type: number, minimum: 2.0e-3, maximum: 0.04, default: 0.01}
  pool_case:
    type: object
    additionalProperties: false
    description: a pool case (pool/io/config.py PoolCase; every key optional, defaults = paper Table 5)
    properties:
      mode: {enum: [conduction, flow], default: conduction, description: "conduction (thermal only) or flow (melt flow with buoyancy, surface tension, Marangoni force, arc pressure and shear: pool.scheme.weld)"}
      model: {enum: [mps, fem], default: mps, description: "pool model: mps (the paper's particle pool, free surface) or fem (the Eulerian FEM pool on scikit-fem, flat top surface, enthalpy-porosity: pool.fem)"}
      fem:
        type: object
        additionalProperties: false
        description: "the Eulerian FEM pool (model: fem; pool/io/config.py FemConfig)"
        if: {properties: {geometry: {const: planar}}, required: [geometry]}
        then: {properties: {lorentz: {const: false}}}
        properties:
          geometry: {enum: [axisymmetric, planar], description: "axisymmetric disc under the arc axis (q(r)) or the MPS plate's planar cross-section (q(|x|) per metre of depth)"}
          radius: {type: number, exclusiveMinimum: 0, description: "disc radius of the axisymmetric plate [m]"}
          n_radial: {type: integer, minimum: 2, description: "mesh cells from the axis to the rim"}
          n_depth: {type: integer, minimum: 2, description: "mesh cells through the thickness"}
          radial_cell: {type: number, exclusiveMinimum: 0, description: "radial cell size out to uniform_radius [m]"}
          uniform_radius: {type: number, minimum: 0, description: "radius of the uniformly meshed pool region [m]"}
          first_depth_cell: {type: number, exclusiveMinimum: 0, description: "cell height at the top surface (geometric growth below) [m]"}
          uniform_depth: {type: number, minimum: 0, description: "depth of the resolved zone under the top surface, cells growing by depth_growth up to radial_cell (0: geometric growth to the bottom) [m]"}
          depth_growth: {type: number, minimum: 1, maximum: 2, description: "growth factor of the cell height in the resolved zone [1]"}
          dt_initial: {type: number, exclusiveMinimum: 0, description: "first time step [s]"}
          dt_max: {type: number, exclusiveMinimum: 0, description: "largest time step [s]"}
          rtol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "local error tolerance of the adaptive step [1]"}
          velocity_floor: {type: number, exclusiveMinimum: 0, description: "smallest velocity scale of the step control [m s-1]"}
          lattice_spacing: {type: number, exclusiveMinimum: 0, description: "spacing of the regular output lattice of pool.nc [m]"}
          lorentz: {type: boolean, description: "Lorentz force J x B of the arc file's anode current entering the plate (axisymmetric only; pool.fem.lorentz); false in the paper-comparison cases"}
          electrical_conductivity: {type: number, exclusiveMinimum: 0, description: "electrical conductivity of the plate for the Lorentz force [S m-1] (steel, Kou & Sun 1985; sets the potential, not the force)"}
      plate:
        type: object
        additionalProperties: false
        description: the plate cross-section, centred on the arc axis (x = 0), top surface at y = 0
        properties:
          nx: {type: integer, minimum: 3, description: "particles across the width"}
          ny: {type: integer, minimum: 3, description: "particles through the thickness"}
          spacing: {type: number, exclusiveMinimum: 0, maximum: 0.01, description: "particle spacing r0 [m]"}
          initial_temperature: {type: number, exclusiveMinimum: 0, description: "[K]"}
          position_jitter: {type: number, minimum: 0, maximum: 0.1, default: 0.0, description: "uniform initial offsets of every particle in [-a, a] spacings (ensemble perturbation; 0: exact lattice)"}
          seed: {type: integer, minimum: 0, default: 0, description: "seed of the jitter's random stream (PCG64)"}
      material:
        type: object
        additionalProperties: false
        description: the plate material (defaults = iron, paper Table 5)
        properties:
          name: {type: string, description: "label of the material"}
          density: {type: number, exclusiveMinimum: 0, description: "[kg m-3]"}
          cp_solid: {type: number, exclusiveMinimum: 0, description: "[J kg-1 K-1]"}
          cp_liquid: {type: number, exclusiveMinimum: 0, description: "[J kg-1 K-1]"}
          melting_temperature: {type: number, exclusiveMinimum: 0, description: "[K]"}
          latent_heat: {type: number, minimum: 0, description: "[J m-3]"}
          k_solid_temperature: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}, description: "table temperatures [K]"}
          k_solid: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}, description: "solid conductivity table [W m-1 K-1]"}
          k_liquid_temperature: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}, description: "table temperatures [K]"}
          k_liquid: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}, description: "liquid conductivity table [W m-1 K-1]"}
      surface:
        type: object
        additionalProperties: false
        description: heat losses of the exposed surface (paper Eqs. 11-13) and the optional evaporation loss
        properties:
          emissivity: {type: number, minimum: 0, maximum: 1, description: "[1]"}
          heat_transfer_coefficient: {type: number, minimum: 0, description: "[W m-2 K-1]"}
          ambient_temperature: {type: number, exclusiveMinimum: 0, description: "[K]"}
          n_sides: {type: integer, minimum: 1, description: "N_s of paper Eq. 12 (4 in 2-D)"}
          area_model: {enum: [eq12, eq12_flat_calibrated], description: "surface area: paper Eq. 12 as printed, or calibrated so a flat face has area l0 per particle"}
          evaporation: {enum: [none, langmuir], description: "evaporation heat loss: none (the paper) or Hertz-Knudsen-Langmuir with Clausius-Clapeyron vapour pressure"}
          boiling_temperature: {type: number, exclusiveMinimum: 0, description: "normal boiling point [K]"}
          vaporization_heat: {type: number, exclusiveMinimum: 0, description: "heat of vaporisation [J kg-1]"}
          molar_mass: {type: number, exclusiveMinimum: 0, description: "[kg mol-1]"}
          boiling_pressure: {type: number, exclusiveMinimum: 0, description: "vapour pressure at the boiling point [Pa]"}
      numerics:
        type: object
        additionalProperties: false
        description: run length, time step and MPS effective radii
        properties:
          end_time: {type: number, exclusiveMinimum: 0, description: "welding time simulated [s]"}
          dt_max: {type: number, exclusiveMinimum: 0, description: "time-step ceiling [s]"}
          safety_factor: {type: number, exclusiveMinimum: 0, maximum: 1, description: "fraction of the stability limit used [1]"}
          re_laplacian: {type: number, exclusiveMinimum: 1, description: "Laplacian effective radius [units of r0]"}
          re_number_density: {type: number, exclusiveMinimum: 1, description: "number-density effective radius [units of r0]"}
      output:
        type: object
        additionalProperties: false
        description: what pool.nc records and how often a checkpoint is written
        properties:
          snapshot_interval: {type: number, exclusiveMinimum: 0, description: "[s]"}
          metrics_interval: {type: number, exclusiveMinimum: 0, description: "[s]"}
          checkpoint_interval: {type: number, exclusiveMinimum: 0, description: "simulated time between checkpoints <out>.checkpoint.npz [s] (a rerun with the same arguments resumes from the last one)"}
      flow:
        type: object
        additionalProperties: false
        description: melt flow (mode flow only; pool/io/config.py FlowConfig)
        properties:
          viscosity_model: {enum: [assael2006, constant], description: "liquid-iron viscosity mu(T) of Assael et al. 2006, or the constant 'viscosity'"}
          viscosity: {type: number, exclusiveMinimum: 0, description: "constant dynamic viscosity [Pa s]"}
          thermal_expansion: {type: number, minimum: 0, description: "Boussinesq volumetric expansion coefficient [K-1]"}
          gravity: {type: number, minimum: 0, description: "[m s-2]"}
          courant: {type: number, exclusiveMinimum: 0, maximum: 1, description: "Courant number of the adaptive step [1]"}
          ppe_rtol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "PPE relative residual tolerance [1]"}
          mushy_constant: {type: number, minimum: 0, description: "Carman-Kozeny mushy-zone constant C [kg m-3 s-1] (Voller & Prakash 1987)"}
      surface_forces:
        type: object
        additionalProperties: false
        description: surface tension, Marangoni force, wettability (mode flow only)
        properties:
          model: {enum: [continuum, paper], description: "paper: the potential model of Eqs. 16-22 on the outermost particles (default); continuum: the continuum surface force on the colour-function band"}
          law: {enum: [paper_table5, linear, sahoo1988], description: "sigma(T) law"}
          sign: {enum: [-1, 1, -1.0, 1.0], description: "paper_table5: sign of dsigma/dT (-1 pure iron, +1 the paper's comparison case)"}
          sigma_m: {type: number, exclusiveMinimum: 0, description: "linear law: sigma at T_m [N m-1]"}
          dsigma_dT: {type: number, description: "linear law: dsigma/dT [N m-1 K-1]"}
          sulfur_wt_pct: {type: number, minimum: 0, description: "sahoo1988: sulfur activity ~ wt% [1]"}
          delta_s: {type: number, minimum: 0, description: "Eq. 20 correction constant [1]"}
          delta_m: {type: number, minimum: 0, description: "Eq. 21 correction constant [1]"}
          contact_angle_deg: {type: number, minimum: 0, maximum: 180, description: "liquid-wall contact angle [deg] (wall particles only)"}
          tangential_traction: {enum: [viscous_layer, outermost], description: "viscous_layer: Marangoni force and arc shear shared with the layers below as the viscous Laplacian's boundary term; outermost: on the outermost particles (paper)"}
          sin_min: {type: number, exclusiveMinimum: 0, maximum: 1, description: "lower bound of sin(theta) in the Eq. 20 gain cos/sin^3 [1]; 1: at most the string tension 2 sigma per particle"}
          load_particles: {enum: [outermost, top_surface], description: "liquid particles that carry the Marangoni force and the arc loads: the outermost of Eq. 20 (paper) or also every arc-heated top-surface particle"}
      arc_forces:
        type: object
        additionalProperties: false
        description: arc pressure and shear on the outermost surface particles (mode flow only)
        properties:
          shear_model: {enum: [traction, eq25, none], description: "traction: the arc's anode shear stress; eq25: the paper's virtual velocity from the arc velocity field"}
          pressure_particles: {enum: [surface, outermost, traction], description: "surface: arc pressure is the Dirichlet pressure of every arc-side free-surface particle; outermost: of the outermost particles only (paper 2.4 literally; ejects particles); traction: the equivalent normal load p_arc/(rho l0) on the outermost particles, Dirichlet 0"}
          gas_viscosity: {type: number, exclusiveMinimum: 0, description: "mu_gas = rho_gas nu_gas of Eq. 25 [Pa s]"}
          pressure_scale: {type: number, minimum: 0, description: "factor on the arc pressure [1]"}
          shear_scale: {type: number, minimum: 0, description: "factor on the arc shear [1]"}
