# A Slurm cluster, through Snakemake's own Slurm executor (Snakemake >= 7.19, `--slurm`): each cell
# one sbatch job asking for the study's threads (cpus_per_task), mem_mb and runtime; run from a
# login node in the repository root on a shared file system, with vilivo built there.
# `snakemake --profile workflow/profiles/slurm paper`. Set the partition and account for your site.
snakefile: workflow/Snakefile
slurm: true
jobs: 64
default-resources:
  - slurm_partition=compute
  - slurm_account=vilivo
  - mem_mb=3000
  - runtime=120
rerun-incomplete: true
# A cell reruns when its inputs (the scenario, the vilivo program) are newer or its parameters
# changed; an edit of the Snakefile's command text alone (Snakemake's "code" trigger) does not.
rerun-triggers: [mtime, params, input]
keep-going: true
latency-wait: 60
