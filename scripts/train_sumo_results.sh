#!/usr/bin/env bash
# Train the five methods and ours (rd-acppo-lp) on SUMO with the default scenario and keep each
# run's metrics.csv, policy.pt and policy snapshots (every 500 episodes: snapshots.csv and
# snapshots/, for learning curves) under results/sumo/<method>/seed<S>/.
#   bash scripts/train_sumo_results.sh            # seeds 0-4, 2 runs at a time
#   SEEDS="0 1 2" JOBS=1 EPISODES=8000 METHODS=fixed-ppo bash scripts/train_sumo_results.sh
# Run folders (checkpoints, TensorBoard) go to runs/sumo/; a stopped run is resumed.
set -euo pipefail
cd "$(dirname "$0")/.."
SEEDS=${SEEDS:-"0 1 2 3 4"}
JOBS=${JOBS:-2}
EPISODES=${EPISODES:-20000}
METHODS=${METHODS:-"rd-acppo-exp rd-acppo-equal random-cppo manual-cppo fixed-ppo rd-acppo-lp"}
BIN=${BIN:-.venv/bin/sumo-acl}

one() {
  local method=$1 seed=$2 run="runs/sumo/$1/seed$2" keep="results/sumo/$1/seed$2"
  local resume=()
  [[ -f "$run/checkpoint.pt" ]] && resume=(--resume)
  "$BIN" train --backend sumo --method "$method" --seed "$seed" --episodes "$EPISODES" \
    --eval-episodes 0 --no-progress --out "$run" "${resume[@]}" > "$run.log" 2>&1 \
    || { echo "FAILED: $method seed $seed (see $run.log)"; return 1; }
  mkdir -p "$keep"
  rm -rf "$keep/snapshots"
  cp -r "$run/metrics.csv" "$run/policy.pt" "$run/snapshots.csv" "$run/snapshots" "$keep/" \
    || { echo "FAILED: copying $run to $keep"; return 1; }
  echo "$method seed $seed: $(grep '^trained' "$run.log")"
}
export -f one
export BIN EPISODES
mkdir -p runs/sumo
for m in $METHODS; do mkdir -p "runs/sumo/$m"; done
for m in $METHODS; do for s in $SEEDS; do echo "$m $s"; done; done \
  | xargs -P "$JOBS" -L 1 bash -c 'one "$0" "$1"'
