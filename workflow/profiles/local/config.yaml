# This machine: both cores, cells two at a time at one thread each or one at two (a study's
# `threads`), logs per job under the study's logs/. `snakemake --profile workflow/profiles/local`.
snakefile: workflow/Snakefile
cores: 2
resources:
  - mem_mb=20000
rerun-incomplete: true
keep-going: true
printshellcmds: false
