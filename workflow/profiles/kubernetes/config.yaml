# A Kubernetes cluster, through Snakemake's own Kubernetes executor (`--kubernetes`): each cell a
# pod of the project's image (workflow/Dockerfile, built and pushed as docs/workflow.md says), the
# files exchanged through an S3 bucket (Snakemake's default remote provider; credentials from the
# usual AWS_* environment). `snakemake --profile workflow/profiles/kubernetes paper`. Set the
# namespace, image and bucket for your cluster.
snakefile: workflow/Snakefile
kubernetes: vilivo
container-image: registry.example.org/vilivo:latest
default-remote-provider: S3
default-remote-prefix: vilivo-results/workflow
# The program and the scenes are the image's (workflow/Dockerfile builds them at /vilivo).
config:
  - vilivo=/vilivo/build/bin/vilivo
  - source_root=/vilivo
jobs: 64
default-resources:
  - mem_mb=3000
rerun-incomplete: true
# A cell reruns when its inputs (the scenario, the vilivo program) are newer or its parameters
# changed; an edit of the Snakefile's command text alone (Snakemake's "code" trigger) does not.
rerun-triggers: [mtime, params, input]
keep-going: true
latency-wait: 60
