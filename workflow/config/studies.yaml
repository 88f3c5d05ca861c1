# The experiment matrices of the workflow (docs/workflow.md). A study is a matrix: every combination
# of its axes is one cell, one `vilivo experiment` job (the scenario rendered on the fly, all its
# modes in one pass), summarised, then merged over the seeds into means with 95 % confidence
# intervals. `snakemake --cores 2 <study>` runs one; add a study here (or in a file passed with
# --configfile) to run another.
vilivo: build/bin/vilivo   # the program every cell runs (scripts/build.sh builds it)
out: out/workflow          # out/workflow/<study>/: results tree, cells, table, dashboard, logs

studies:
  # The default target: the two parking sequences, three seeds, at 320x200.
  matrix:
    resolution: 320x200    # camera images WxH (the rig scaled); "" for the rig's own 640x400
    frames: ""             # A:B, the frames of every scenario (end exclusive); "" for all
    modes: [scan, feature, fused, odometry]
    threads: 2             # renderer threads a cell uses (Snakemake runs cores / threads at once)
    mem_mb: 1500           # what a cell needs (measured: about 1.1 GB at 320x200, 2.3 GB at 640x400)
    disk_mb: 100           # its results tree (trajectories, diagnostics, metrics)
    runtime_min: 60        # the wall-time limit a cluster job asks for
    axes:
      scenario: [outdoor-park, indoor-park]  # scenes/scenarios/<name>.yaml
      seed: [1, 2, 3]      # the scenario's seed: its CAN, sensor and segmentation noise
      segmenter: [noisy]   # ground-truth | noisy | onnx
      noise_preset: [fitted]  # fitted | harsh | scenario (the scenario's own segmentation_noise)
      fusion: [information]   # information | paper

  # The paper's experiments: the four Table I sequences and both Fig. 8 hard cases, four modes,
  # the rig's 640x400, three seeds; `snakemake --cores 2 paper` also writes docs/results.md.
  paper:
    resolution: ""
    frames: ""
    modes: [scan, feature, fused, odometry]
    threads: 2
    mem_mb: 3000
    disk_mb: 400
    runtime_min: 240
    axes:
      scenario: [outdoor-park, outdoor-navi, indoor-park, indoor-navi, fig8-scan-poor, fig8-feature-poor]
      seed: [1, 2, 3]
      segmenter: [noisy]
      noise_preset: [fitted]
      fusion: [information]

  # CI's end-to-end check: 2 x 2 (two scenarios, two seeds), the first 40 frames at 320x200.
  ci:
    resolution: 320x200
    frames: "0:40"
    modes: [feature, odometry]
    threads: 1
    mem_mb: 1500
    disk_mb: 20
    runtime_min: 10
    axes:
      scenario: [outdoor-park, indoor-park]
      seed: [1, 2]
      segmenter: [noisy]
      noise_preset: [fitted]
      fusion: [information]
