#!/usr/bin/env bash
# Train here, test there: RD-ACPPO (Exp) trained on the default junction family
# (results/sumo-family/, scenarios/family.toml) and on cross4 (results/sumo/), seeds SEEDS, and
# the reference drivers, each tested on SUMO on the six held-out junctions
# (networks/families/heldout/) in fixed and in steady traffic; then the generalization report.
#   bash scripts/generalization.sh                      # 100 test episodes per N_sv, 2 at a time
#   TRAFFIC=fixed EPISODES=50 bash scripts/generalization.sh
# An evaluation folder that holds eval.toml is kept (delete it to redo); logs go to runs/.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-.venv/bin/sumo-acl}
EPISODES=${EPISODES:-100}
JOBS=${JOBS:-2}
SEEDS=${SEEDS:-"0 1 2"}
TRAFFIC=${TRAFFIC:-"fixed steady"}
DRIVERS=${DRIVERS-"keep faster gap"}
OUT=${OUT:-results/generalization}
REPORT=${REPORT:-reports/generalization}
LOGS=${LOGS:-runs/generalization-logs}
export BIN EPISODES LOGS

evaluations() {  # one line each: policy, network, traffic, output folder, scenario it trained on
  local net name sub s d
  for net in networks/families/heldout/heldout-*/; do
    net=${net%/}
    name=$(basename "$net")
    for traffic in $TRAFFIC; do
      sub=$name
      [[ "$traffic" == steady ]] && sub="$name-steady"
      for s in $SEEDS; do
        echo "results/sumo-family/rd-acppo-exp/seed$s/policy.pt $net $traffic $OUT/family/$sub/rd-acppo-exp/seed$s scenarios/family.toml"
        echo "results/sumo/rd-acppo-exp/seed$s/policy.pt $net $traffic $OUT/cross4/$sub/rd-acppo-exp/seed$s scenarios/fixed.toml"
      done
      for d in $DRIVERS; do
        echo "driver:$d $net $traffic $OUT/drivers/$sub/$d/ref scenarios/fixed.toml"
      done
    done
  done
}

one() {
  local policy=$1 net=$2 traffic=$3 out=$4 scenario=$5 who log
  [[ -f "$out/eval.toml" ]] && return 0
  who=(--policy "$policy")
  [[ "$policy" == driver:* ]] && who=(--driver "${policy#driver:}")
  log="$LOGS/${out//\//_}.log"
  mkdir -p "$(dirname "$out")" "$LOGS"
  # Each policy is tested with the observation it trained on (the family's has the approach
  # frame and the right-of-way row, cross4's neither).
  "$BIN" evaluate "${who[@]}" --scenario "$scenario" --network "$net" --traffic "$traffic" \
    --episodes "$EPISODES" \
    --no-ssm --no-progress --out "$out" > "$log" 2>&1 \
    || { echo "FAILED: $policy on $net, $traffic traffic (see $log)"; return 1; }
}
export -f one

start=$(date +%s)
evaluations | xargs -P "$JOBS" -L 1 bash -c 'one "$@"' _
echo "evaluations: $(( $(date +%s) - start )) s"
"$BIN" compare "$OUT" --out "$REPORT" --no-trace
