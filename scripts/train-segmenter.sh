#!/usr/bin/env bash
# Trains the learned free-space segmenter that ships as vilivo/frontend/models/free-space-small.onnx
# (`--segmenter onnx`), from the simulator's own labels, on this machine's CPU. A documented step,
# not part of CI (docs/frontend.md has the figures of the committed model):
#
#   bash scripts/train-segmenter.sh                        # about 40 min on 2 cores
#   VILIVO_TRAIN_EPOCHS=12 bash scripts/train-segmenter.sh # 11 min of training, a weaker model
#
# 1. Scenes the committed ones are not: the generator's four kinds at seeds 21-24.
# 2. Paths on them: the committed navi, park and Fig. 8 scenarios with the scene swapped and
#    other seeds (their collision check still runs).
# 3. `vilivo segmenter data`: every 16th camera frame's surround view with its free-space labels.
# 4. scripts/train_segmenter.py: trains FreeSpaceNet (seed VILIVO_TRAIN_SEED, default 7), exports
#    ONNX to VILIVO_TRAIN_MODEL (default the shipped file).
# 5. `vilivo segmenter score` of the new model on the committed scenes, which it never saw.
# Outputs under VILIVO_TRAIN_OUT (default out/segmenter); resumable: scenes, data and the model are
# not made again when present (delete them to start over).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --training
bash scripts/build.sh build >/dev/null
out="${VILIVO_TRAIN_OUT:-out/segmenter}"
seed="${VILIVO_TRAIN_SEED:-7}"
epochs="${VILIVO_TRAIN_EPOCHS:-24}"
model="${VILIVO_TRAIN_MODEL:-vilivo/frontend/models/free-space-small.onnx}"
vilivo=build/bin/vilivo
root="$PWD"
mkdir -p "$out/scenes" "$out/scenarios" "$(dirname "$model")"

# 1. Scenes.
for k in "outdoor 21" "indoor 22" "scan_poor 23" "feature_poor 24"; do
  set -- $k
  [ -f "$out/scenes/$1-$2.glb" ] || $vilivo scene generate --kind "$1" --seed "$2" -o "$out/scenes/$1-$2.glb"
done

# 2. Scenarios: name, scene and seed swapped, paths made absolute.
while read -r scenario scene s; do
  sed -e "s|^name: .*|name: train-$scenario|" \
      -e "s|^scene: .*|scene: $root/$out/scenes/$scene.glb|" \
      -e "s|^rig: \.\./|rig: $root/scenes/|" \
      -e "s|^seed: .*|seed: $s|" \
      "scenes/scenarios/$scenario.yaml" > "$out/scenarios/train-$scenario.yaml"
done <<'LIST'
outdoor-navi outdoor-21 1021
indoor-navi indoor-22 1022
fig8-scan-poor scan_poor-23 1023
fig8-feature-poor feature_poor-24 1024
outdoor-park outdoor-21 1031
indoor-park indoor-22 1032
LIST

# 3. Data.
for f in "$out"/scenarios/train-*.yaml; do
  name=$(basename "$f" .yaml)
  if [ -n "$(ls "$out/data/$name" 2>/dev/null | head -1)" ]; then continue; fi
  $vilivo segmenter data "$f" --every 16 -o "$out/data"
done

# 4. Training.
if [ ! -f "$model" ] || [ -n "${VILIVO_TRAIN_FORCE:-}" ]; then
  /usr/bin/python3 scripts/train_segmenter.py "$out"/data/train-* -o "$model" --epochs "$epochs" --seed "$seed" \
    | tee "$out/training.log"
fi

# 5. Validation on the committed scenes.
$vilivo segmenter score scenes/scenarios/outdoor-park.yaml scenes/scenarios/indoor-park.yaml \
  scenes/scenarios/fig8-scan-poor.yaml scenes/scenarios/fig8-feature-poor.yaml \
  --model "$model" --every 50 | tee "$out/validation.txt"
