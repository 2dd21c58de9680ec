#!/usr/bin/env bash
# From nothing to the results report (reports/report.md, its tables and figures):
#   1. train the paper's five methods and ours (rd-acppo-lp) on SUMO, seeds SEEDS (0-2), 20000
#      episodes each (scripts/train_results.sh; 2 runs at a time on the 2-core development
#      machine, see results/README.md for the times);
#   2. train the same six methods on highway-env, seeds HIGHWAY_TRAIN_SEEDS (0-2), the paper's
#      8000 episodes each (scripts/train_results.sh with BACKEND=highway);
#   2b. only if SB3_METHODS is set (e.g. rd-acppo-exp, with TRAIN_DIRS="sumo highway sumo-sb3"):
#      train them with stable-baselines3's PPO on SUMO, seeds SB3_SEEDS (0-2), 20000 episodes
#      (LEARNER=sb3 scripts/train_results.sh), into results/sumo-sb3/: rows "... with SB3 PPO";
#   3. test every policy on SUMO (200 episodes per N_sv, with SUMO's safety measures) and on
#      highway-env (HIGHWAY_EPISODES, 200 by default, per N_sv): every cell of the
#      cross-backend matrix from every training seed;
#   4. test the reference drivers (keep, faster, gap, gap-steady) on both backends, the same scenes;
#   5. test every run's policy snapshots on its own backend, SNAPSHOT_EPISODES (50) per N_sv on
#      SUMO and HIGHWAY_SNAPSHOT_EPISODES (10) on highway-env (learning curves:
#      results/BACKEND/METHOD/seedS/evals.csv; the snapshots are in runs/ or results/);
#   6. build the report (sumo-acl compare).
#
#   bash scripts/reproduce_paper.sh                       # everything
#   SKIP_TRAIN=1 bash scripts/reproduce_paper.sh          # results/ has the runs already
#   SEEDS="0 1" HIGHWAY_TRAIN_METHODS="" HIGHWAY_EPISODES=20 bash scripts/reproduce_paper.sh
#   SKIP_TRAIN=1 TEST_BACKENDS=sumo bash scripts/reproduce_paper.sh   # SUMO tests only
#
# A stopped run is resumed; an evaluation folder with eval.toml is kept (delete it to redo).
# Wall-clock times of the steps go to $OUT/timings.txt and into the report.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-.venv/bin/sumo-acl}
# The committed results are the fixed-traffic track; SCENARIO=scenarios/paper.toml: steady traffic.
SCENARIO=${SCENARIO:-scenarios/fixed.toml}
SEEDS=${SEEDS:-"0 1 2"}
JOBS=${JOBS:-2}
SKIP_TRAIN=${SKIP_TRAIN:-0}
EPISODES=${EPISODES:-200}                      # SUMO test episodes per N_sv
HIGHWAY_EPISODES=${HIGHWAY_EPISODES:-200}      # highway-env test episodes per N_sv
HIGHWAY_TRAIN_SEEDS=${HIGHWAY_TRAIN_SEEDS:-"0 1 2"}
HIGHWAY_TRAIN_METHODS=${HIGHWAY_TRAIN_METHODS-"rd-acppo-exp rd-acppo-equal random-cppo manual-cppo fixed-ppo rd-acppo-lp"}
HIGHWAY_TRAIN_EPISODES=${HIGHWAY_TRAIN_EPISODES:-8000}
SB3_METHODS=${SB3_METHODS-""}                    # trained with SB3's PPO too ("": none)
SB3_SEEDS=${SB3_SEEDS:-"0 1 2"}
DRIVERS=${DRIVERS-"keep faster gap gap-steady"}  # reference drivers tested on both backends
TEST_BACKENDS=${TEST_BACKENDS:-"sumo highway"}   # backends the policies and drivers are tested on
SNAPSHOT_EPISODES=${SNAPSHOT_EPISODES:-50}       # >0: test every run's snapshots (learning curves); 0: none
# A highway-env test episode costs about four times a SUMO one on the development machine (13
# against 58 a second per core): 10 per N_sv (70 per snapshot, 210 over three seeds) keeps the
# 18 highway-env runs' curves to about a quarter of an hour two at a time
HIGHWAY_SNAPSHOT_EPISODES=${HIGHWAY_SNAPSHOT_EPISODES:-10}
RESULTS=${RESULTS:-results}
RUNS=${RUNS:-runs}                               # the run folders, where the snapshots are
# The run folders under RESULTS that are trained on the scenario's own network (cross4): their
# policies fill the main tables. results/sumo-family/ (trained on a junction family) is tested on
# held-out junctions by scripts/generalization.sh, whose results/generalization/ feeds the
# report's generalization table.
TRAIN_DIRS=${TRAIN_DIRS:-"sumo highway"}
GENERALIZATION=${GENERALIZATION:-results/generalization}
EVALS=${EVALS:-runs/eval}
OUT=${OUT:-reports}
export OMP_NUM_THREADS=1 SCENARIO BIN EPISODES HIGHWAY_EPISODES EVALS

mkdir -p "$OUT"
TIMINGS="$OUT/timings.txt"
: > "$TIMINGS"
timed() {  # timed "what" command...: run it and note its wall-clock time
  local what=$1 start
  shift
  start=$(date +%s)
  "$@"
  echo "$what: $(( $(date +%s) - start )) s" | tee -a "$TIMINGS"
}

if [[ "$SKIP_TRAIN" != 1 ]]; then
  timed "training on SUMO (6 methods x seeds $SEEDS, $JOBS at a time)" \
    env SEEDS="$SEEDS" JOBS="$JOBS" bash scripts/train_results.sh
  if [[ -n "$HIGHWAY_TRAIN_METHODS" ]]; then
    timed "training on highway-env ($HIGHWAY_TRAIN_METHODS x seeds $HIGHWAY_TRAIN_SEEDS, $HIGHWAY_TRAIN_EPISODES episodes, $JOBS at a time)" \
      env BACKEND=highway SEEDS="$HIGHWAY_TRAIN_SEEDS" JOBS="$JOBS" \
      EPISODES="$HIGHWAY_TRAIN_EPISODES" METHODS="$HIGHWAY_TRAIN_METHODS" bash scripts/train_results.sh
  fi
  if [[ -n "$SB3_METHODS" ]]; then
    timed "training with SB3's PPO on SUMO ($SB3_METHODS x seeds $SB3_SEEDS, $JOBS at a time)" \
      env LEARNER=sb3 SEEDS="$SB3_SEEDS" JOBS="$JOBS" METHODS="$SB3_METHODS" bash scripts/train_results.sh
  fi
fi

# One line per evaluation: policy, trained-on backend, method, seed, tested-on backend.
# A reference driver is the policy "driver:NAME", in EVALS/drivers/TESTED_ON/NAME/ref.
one_eval() {
  local policy=$1 train=$2 method=$3 seed=$4 test=$5 episodes=$EPISODES who
  local out="$EVALS/$train/$test/$method/$seed"
  [[ "$test" == highway ]] && episodes=$HIGHWAY_EPISODES
  [[ -f "$out/eval.toml" ]] && return 0
  mkdir -p "$out"
  who=(--policy "$policy")
  [[ "$policy" == driver:* ]] && who=(--driver "${policy#driver:}")
  "$BIN" evaluate --scenario "$SCENARIO" "${who[@]}" --backend "$test" --episodes "$episodes" --no-progress \
    --out "$out" > "$out.log" 2>&1 || { echo "FAILED: evaluate $policy on $test (see $out.log)"; return 1; }
}
export -f one_eval

evaluations() {
  local policy rest train method seed
  for dir in $TRAIN_DIRS; do for policy in "$RESULTS/$dir"/*/seed*/policy.pt; do
    [[ -f "$policy" ]] || continue
    rest=${policy#"$RESULTS"/}
    IFS=/ read -r train method seed _ <<< "$rest"
    tests sumo && echo "$policy $train $method $seed sumo"
    tests highway && echo "$policy $train $method $seed highway"
  done; done
  for driver in $DRIVERS; do  # the reference drivers, on the same test scenes
    tests sumo && echo "driver:$driver drivers $driver ref sumo"
    tests highway && echo "driver:$driver drivers $driver ref highway"
  done
  return 0
}

tests() { [[ " $TEST_BACKENDS " == *" $1 "* ]]; }  # is backend $1 among TEST_BACKENDS?

mkdir -p "$EVALS"
evaluations > "$EVALS/list.txt"
n=$(wc -l < "$EVALS/list.txt")
[[ "$n" -gt 0 ]] || { echo "no policies under $RESULTS/{${TRAIN_DIRS// /,}}/*/seed*/: train first"; exit 1; }
done_before=0
while read -r policy train method seed test; do
  [[ -f "$EVALS/$train/$test/$method/$seed/eval.toml" ]] && done_before=$((done_before + 1))
done < "$EVALS/list.txt"
timed "evaluation ($n policy x backend pairs, $done_before of them done by an earlier run and skipped; SUMO $EPISODES, highway-env $HIGHWAY_EPISODES episodes per N_sv, $JOBS at a time)" \
  xargs -P "$JOBS" -L 1 bash -c 'one_eval "$@"' _ < "$EVALS/list.txt"
if [[ "$SNAPSHOT_EPISODES" -gt 0 ]]; then  # RUN/evals.csv of each run, resumable
  snapshots() {
    local run backend dir episodes
    for dir in $TRAIN_DIRS; do  # each run's snapshots on the backend it trained on
      backend=${dir%%-*}  # sumo-sb3: sumo
      tests "$backend" || continue
      episodes=$SNAPSHOT_EPISODES
      [[ "$backend" == highway ]] && episodes=$HIGHWAY_SNAPSHOT_EPISODES
      for run in "$RESULTS/$dir"/*/seed*; do
        [[ -f "$run/snapshots.csv" ]] || continue
        local from=$run
        if [[ ! -d "$run/snapshots" ]]; then  # results/ keeps the index; the snapshots stay in runs/
          from=$RUNS/${run#"$RESULTS"/}
          [[ -d "$from/snapshots" ]] \
            || { echo "FAILED: the snapshots of $run are in neither $run nor $from"; return 1; }
        fi
        "$BIN" evaluate --scenario "$SCENARIO" --snapshots "$from" --backend "$backend" --episodes "$episodes" \
          --jobs "$JOBS" --no-progress >> "$EVALS/snapshots.log" 2>&1 \
          || { echo "FAILED: snapshots of $from"; return 1; }
        if [[ "$from" != "$run" ]]; then  # the curves and what made them (evals.toml)
          for f in evals.toml evals.csv; do
            cp "$from/$f" "$run/$f.tmp" && mv "$run/$f.tmp" "$run/$f"
          done
        fi
      done
    done
  }
  timed "snapshot evaluations (SUMO $SNAPSHOT_EPISODES, highway-env $HIGHWAY_SNAPSHOT_EPISODES episodes per N_sv and snapshot)" snapshots
fi
timed "report (sumo-acl compare)" \
  "$BIN" compare --scenario "$SCENARIO" $(for d in $TRAIN_DIRS; do [[ -d "$RESULTS/$d" ]] && echo "$RESULTS/$d"; done) \
    $([[ -d "$GENERALIZATION" ]] && echo "$GENERALIZATION") "$EVALS" --out "$OUT" --timings "$TIMINGS"
echo "report: $OUT/report.md"
