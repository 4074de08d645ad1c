# The cohort workflow on a Slurm cluster (README, "Many recordings"):
#   snakemake --profile workflow/profiles/slurm --snakefile workflow/Snakefile \
#       --config recordings=DIR results=OUT [axes=...]
# Each recording is one Slurm job (sbatch), asking for the rule's threads as
# --cpus-per-task, its mem_mb as --mem and its runtime (minutes) as -t; cohort.csv and
# cohort.html are made on the submitting node. Give the account and partition where the
# cluster needs them: --default-resources slurm_account=ACC slurm_partition=PART.
# snakemake's Slurm executor reads $USER (KeyError: 'USER' where a shell leaves it unset),
# and asks sacct for each job's state, falling back to scontrol without accounting.
slurm: true
# Slurm jobs queued or running at once.
jobs: 100
# A shared file system can show a job's outputs to the submitting node late.
latency-wait: 60
# A job that Slurm killed (time limit, node failure) left its outputs incomplete.
rerun-incomplete: true
