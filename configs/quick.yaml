# Quick arcpool workflow (issue 7): the Table 5 plate (18 mm x 6 mm) at a coarser spacing
# r0 = 0.3 mm (60 x 20 particles) in flow mode, 0.6 s of welding, both signs of dsigma/dT
# (paper Table 5 law as printed), both arc inputs (FEM and Gaussian 200 A). The paper's trend
# is negative dsigma/dT -> outward surface flow, wider and shallower pool; positive -> inward,
# narrower and deeper. Measured 2026-12-12 from a fresh clone (session 3: capillary time-step
# bound at the flow Courant number 0.2 and the energy step over the flow steps, pool.weld
# "Time step"; pools and plots 57 s on 2 cores with the arc files already built — the FEM arc
# takes about 41 s; fusion depth / width / depth-width / mean outward surface velocity over
# the second half):
#   fem200   neg 1.80 / 9.60 mm / 0.188 / +46 mm/s    pos 2.10 / 7.80 mm / 0.269 / -15 mm/s
#   gauss200 neg 1.50 / 8.12 mm / 0.185 / +47 mm/s    pos 1.87 / 6.60 mm / 0.283 / -25 mm/s
# i.e. the paper's trend in flow direction and shape for both arcs.
arc_cases:
  fem200:
    model: fem               # axisymmetric LTE argon arc on scikit-fem (arc/fem)
    current_A: 200.0
    arc_length_m: 0.005
    cathode_tip_angle_deg: 60.0
    gas_flow_lpm: 10.0
    gas: argon
  gauss200:
    model: gaussian          # Tsai & Eagar surface model, maxima matched to Delgado-Alvarez et al. 2021
    current_A: 200.0
    arc_length_m: 0.005
    cathode_tip_angle_deg: 60.0
    gas_flow_lpm: 10.0
    gas: argon
pool_cases:
  quick_neg:
    mode: flow
    plate: {nx: 60, ny: 20, spacing: 3.0e-4}
    numerics: {end_time: 0.6, dt_max: 5.0e-5}
    surface_forces: {law: paper_table5, sign: -1.0}
    output: {snapshot_interval: 0.1, metrics_interval: 0.01, checkpoint_interval: 0.1}
  quick_pos:
    mode: flow
    plate: {nx: 60, ny: 20, spacing: 3.0e-4}
    numerics: {end_time: 0.6, dt_max: 5.0e-5}
    surface_forces: {law: paper_table5, sign: 1.0}
    output: {snapshot_interval: 0.1, metrics_interval: 0.01, checkpoint_interval: 0.1}
runs:
  - {arc: fem200, pool: quick_neg}
  - {arc: fem200, pool: quick_pos}
  - {arc: gauss200, pool: quick_neg}
  - {arc: gauss200, pool: quick_pos}
