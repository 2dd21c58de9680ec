#!/usr/bin/env bash
# Train the five methods and ours (rd-acppo-lp) on BACKEND (sumo by default, or highway) with
# the default scenario and keep each run's metrics.csv (gzipped), policy.pt and the index of its
# policy snapshots (every 500 episodes: snapshots.csv; the snapshots themselves, for learning
# curves, stay in runs/ unless KEEP_SNAPSHOTS=1) under results/BACKEND/<method>/seed<S>/.
#   bash scripts/train_results.sh                 # SUMO, seeds 0-2, 20000 episodes, 2 at a time
#   BACKEND=highway SEEDS="0 1 2" EPISODES=8000 bash scripts/train_results.sh
#   SEEDS="0 1 2" JOBS=1 EPISODES=8000 METHODS=fixed-ppo bash scripts/train_results.sh
#   LEARNER=sb3 SEEDS="0 1 2" METHODS=rd-acppo-exp bash scripts/train_results.sh   # SB3's PPO
# Run folders (checkpoints, TensorBoard) go to runs/BACKEND/; a stopped run is resumed. With
# LEARNER=sb3 (stable-baselines3's PPO with the method's curriculum) the folders are
# runs/BACKEND-sb3/ and results/BACKEND-sb3/, which also keep run.toml (it names the learner)
# and SB3's model.zip; an SB3 run cannot be resumed, so a stopped one starts over.
set -euo pipefail
cd "$(dirname "$0")/.."
BACKEND=${BACKEND:-sumo}
SEEDS=${SEEDS:-"0 1 2"}  # the committed set; SEEDS="3 4" adds two
JOBS=${JOBS:-2}
EPISODES=${EPISODES:-20000}
METHODS=${METHODS:-"rd-acppo-exp rd-acppo-equal random-cppo manual-cppo fixed-ppo rd-acppo-lp"}
BIN=${BIN:-.venv/bin/sumo-acl}
# The committed results are the fixed-traffic track; SCENARIO=scenarios/paper.toml: steady traffic.
SCENARIO=${SCENARIO:-scenarios/fixed.toml}
LEARNER=${LEARNER:-ours}
KEEP_SNAPSHOTS=${KEEP_SNAPSHOTS:-0}  # 1: copy the snapshots too (else they stay in runs/)
FOLDER=$BACKEND
[[ "$LEARNER" == ours ]] || FOLDER="$BACKEND-$LEARNER"

one() {
  local method=$1 seed=$2 run="runs/$FOLDER/$1/seed$2" keep="results/$FOLDER/$1/seed$2"
  local resume=() extra=()
  [[ -f "$run/checkpoint.pt" ]] && resume=(--resume)
  if [[ "$LEARNER" != ours ]]; then
    rm -rf "$run"  # no checkpoints: a stopped run starts over
    extra=("$run/run.toml" "$run/model.zip")
  fi
  "$BIN" train --scenario "$SCENARIO" --learner "$LEARNER" --backend "$BACKEND" --method "$method" --seed "$seed" \
    --episodes "$EPISODES" --eval-episodes 0 --no-progress --out "$run" "${resume[@]}" \
    > "$run.log" 2>&1 || { echo "FAILED: $method seed $seed (see $run.log)"; return 1; }
  mkdir -p "$keep"
  rm -rf "$keep/snapshots" "$keep/metrics.csv"
  # metrics.csv is kept gzipped (-n: no name or time in the header, so the same run gives the
  # same bytes): a 20,000-episode run's file is 2.4 MB of text, a quarter of that compressed.
  gzip -n -9 -c "$run/metrics.csv" > "$keep/metrics.csv.gz.tmp" && mv "$keep/metrics.csv.gz.tmp" \
    "$keep/metrics.csv.gz" || { echo "FAILED: compressing $run/metrics.csv"; return 1; }
  cp -r "$run/policy.pt" "$run/snapshots.csv" "${extra[@]}" "$keep/" \
    || { echo "FAILED: copying $run to $keep"; return 1; }
  if [[ "$KEEP_SNAPSHOTS" == 1 ]]; then
    cp -r "$run/snapshots" "$keep/" || { echo "FAILED: copying $run/snapshots"; return 1; }
  fi
  echo "$method seed $seed: $(grep '^trained' "$run.log")"
}
export -f one
export BIN EPISODES BACKEND LEARNER FOLDER KEEP_SNAPSHOTS
for m in $METHODS; do mkdir -p "runs/$FOLDER/$m"; done
for m in $METHODS; do for s in $SEEDS; do echo "$m $s"; done; done \
  | xargs -P "$JOBS" -L 1 bash -c 'one "$0" "$1"'
