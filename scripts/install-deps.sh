#!/usr/bin/env bash
# Installs the Debian packages ViLiVO needs. Non-interactive and idempotent:
# a package already installed is not touched, and nothing runs when all are present.
#   bash scripts/install-deps.sh             # building, testing, the main job
#   bash scripts/install-deps.sh --training  # also PyTorch, for scripts/train-segmenter.sh
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config ninja-build
  libembree-dev            # Embree 3 ray tracing (sim renderer)
  libosmesa6-dev           # OSMesa offscreen rasteriser (sim cross-check backend)
  libopencv-dev            # OpenCV 4.6: images, ORB, fisheye cross-check, DNN
  libeigen3-dev            # Eigen 3.4
  libhwy-dev               # Google Highway: the SIMD kernels, one source for every target
  libceres-dev             # Ceres 2.1 (pose solve, local BA)
  libgtest-dev libgmock-dev googletest
  libbenchmark-dev         # Google Benchmark
  libtinygltf-dev libstb-dev nlohmann-json3-dev
  libyaml-cpp-dev          # rig and scenario files
  libcli11-dev             # the vilivo command line
  libtbb-dev               # parallel loops in the renderer
  libssl-dev               # SHA-256 of dataset files (OpenSSL EVP)
  libpng-dev zlib1g-dev    # the dataset writer's PNG encoder
  libdeflate-dev           # the dataset reader's PNG decoder
  clang-14 libclang-rt-14-dev   # libFuzzer for the scene loader fuzz target
  python3 python3-matplotlib python3-numpy   # eval plots
  # --- added for issue 7 (eval dashboard) ---
  chromium                 # headless browser test of the dashboard page (skips when absent)
  python3-pil              # reading images in the training and results scripts
  # --- added for issue 24 (experiments at scale) ---
  snakemake                # the experiment workflow (workflow/Snakefile; its Slurm and Kubernetes executors)
  python3-kubernetes python3-boto3   # what the Kubernetes profile's executor and S3 remote import
)
if [ "${1:-}" = "--training" ]; then
  PACKAGES+=(python3-torch)  # trains the ONNX free-space segmenter (not needed to run it)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
