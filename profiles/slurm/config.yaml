# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm):
#
#   python3 -m snakemake --profile profiles/slurm all --configfile configs/config.yaml
#   python3 -m snakemake --profile profiles/slurm sweep --configfile configs/sweep.yaml
#
# Every rule of the workflow declares its threads, mem_mb and runtime [min] (Snakefile,
# rules/*.smk); the plugin turns them into sbatch's --cpus-per-task, --mem and --time. The
# target rules (all, validate, sweep, ...) are local rules and run on the submitting node.
# Set your site's account and partition below (or pass --default-resources
# slurm_account=... slurm_partition=... on the command line).
executor: slurm
jobs: 50                      # jobs queued or running at once
latency-wait: 60              # seconds to wait for a job's outputs on a shared file system
retries: 1                    # resubmit a failed job once (node failure, preemption)
rerun-incomplete: true
keep-going: true              # one failed case does not stop the others
printshellcmds: true
default-resources:            # for a rule that declares none (every rule declares its own)
  mem_mb: 2000
  runtime: 30
  # slurm_account: "my_account"
  # slurm_partition: "my_partition"
