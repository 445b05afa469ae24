# Process-map sweep: the FEM arc (arc/fem) at 150-300 A x 3, 5, 10 mm, each heating the
# axisymmetric FEM pool (pool.fem, the spot weld's disc) for 1.0 s with the paper's Table 5
# sigma(T) law as printed, both signs of dsigma/dT. The cases are ordinary arc and pool
# cases of the workflow, so the stages run through the same rules (arc, pool) as the default
# workflow; the process map (fusion depth and width against current, one curve per arc
# length and sigma law), the arc maxima against current and the sweep table come from the
# `sweep` target (rules/sweep.smk, pool.post.sweep):
#
#   python3 -m snakemake --cores 2 --configfile configs/sweep.yaml sweep
#
# Every other key takes its default (the FEM arc's default mesh and tolerances, the FEM
# pool's default disc and mesh).
results_dir: results/sweep
arc_cases:
  fem150A_3mm: &arc {model: fem, current_A: 150.0, arc_length_m: 0.003, cathode_tip_angle_deg: 60.0, gas_flow_lpm: 10.0, gas: argon}
  fem150A_5mm: {<<: *arc, current_A: 150.0, arc_length_m: 0.005}
  fem150A_10mm: {<<: *arc, current_A: 150.0, arc_length_m: 0.01}
  fem200A_3mm: {<<: *arc, current_A: 200.0, arc_length_m: 0.003}
  fem200A_5mm: {<<: *arc, current_A: 200.0, arc_length_m: 0.005}
  fem200A_10mm: {<<: *arc, current_A: 200.0, arc_length_m: 0.01}
  fem250A_3mm: {<<: *arc, current_A: 250.0, arc_length_m: 0.003}
  fem250A_5mm: {<<: *arc, current_A: 250.0, arc_length_m: 0.005}
  fem250A_10mm: {<<: *arc, current_A: 250.0, arc_length_m: 0.01}
  fem300A_3mm: {<<: *arc, current_A: 300.0, arc_length_m: 0.003}
  fem300A_5mm: {<<: *arc, current_A: 300.0, arc_length_m: 0.005}
  fem300A_10mm: {<<: *arc, current_A: 300.0, arc_length_m: 0.01}
pool_cases:
  axi_neg:
    model: fem
    mode: flow
    fem: {geometry: axisymmetric}
    surface_forces: {law: paper_table5, sign: -1.0}
    output: {snapshot_interval: 0.1, metrics_interval: 0.01, checkpoint_interval: 0.1}
  axi_pos:
    model: fem
    mode: flow
    fem: {geometry: axisymmetric}
    surface_forces: {law: paper_table5, sign: 1.0}
    output: {snapshot_interval: 0.1, metrics_interval: 0.01, checkpoint_interval: 0.1}
runs:
  - {arc: fem150A_3mm, pool: axi_neg}
  - {arc: fem150A_3mm, pool: axi_pos}
  - {arc: fem150A_5mm, pool: axi_neg}
  - {arc: fem150A_5mm, pool: axi_pos}
  - {arc: fem150A_10mm, pool: axi_neg}
  - {arc: fem150A_10mm, pool: axi_pos}
  - {arc: fem200A_3mm, pool: axi_neg}
  - {arc: fem200A_3mm, pool: axi_pos}
  - {arc: fem200A_5mm, pool: axi_neg}
  - {arc: fem200A_5mm, pool: axi_pos}
  - {arc: fem200A_10mm, pool: axi_neg}
  - {arc: fem200A_10mm, pool: axi_pos}
  - {arc: fem250A_3mm, pool: axi_neg}
  - {arc: fem250A_3mm, pool: axi_pos}
  - {arc: fem250A_5mm, pool: axi_neg}
  - {arc: fem250A_5mm, pool: axi_pos}
  - {arc: fem250A_10mm, pool: axi_neg}
  - {arc: fem250A_10mm, pool: axi_pos}
  - {arc: fem300A_3mm, pool: axi_neg}
  - {arc: fem300A_3mm, pool: axi_pos}
  - {arc: fem300A_5mm, pool: axi_neg}
  - {arc: fem300A_5mm, pool: axi_pos}
  - {arc: fem300A_10mm, pool: axi_neg}
  - {arc: fem300A_10mm, pool: axi_pos}
