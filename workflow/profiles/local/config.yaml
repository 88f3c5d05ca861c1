# This machine: both cores, cells two at a time at one thread each or one at two (a study's
# `threads`), logs per job under the study's logs/. `snakemake --profile workflow/profiles/local`.
snakefile: workflow/Snakefile
cores: 2
resources:
  - mem_mb=20000
rerun-incomplete: true
# A cell reruns when its inputs (the scenario, the vilivo program) are newer or its parameters
# changed; an edit of the Snakefile's command text alone (Snakemake's "code" trigger) does not.
rerun-triggers: [mtime, params, input]
keep-going: true
printshellcmds: false
