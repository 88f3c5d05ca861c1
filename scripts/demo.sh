#!/usr/bin/env bash
# Quick start, command 1: installs what is missing, builds (Release) and runs the main job.
# Today the main job prints and checks the default rig; later issues extend it to the full
# demo (render a scenario, run ViLiVO in its three modes, evaluate, write the dashboard).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh build
./build/bin/vilivo calib show scenes/rigs/default.yaml
./build/bin/vilivo calib check scenes/rigs/default.yaml
./build/bin/vilivo calib check scenes/rigs/default-640x400.yaml
