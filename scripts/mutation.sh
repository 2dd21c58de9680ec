#!/usr/bin/env bash
# Mutation testing of the modules that hold the paper's equations (see [tool.mutmut] in
# pyproject.toml for the modules and the fast unit tests run against them), then
# reports/mutation.md: mutants, killed and survived per module, and each survivor with the
# reason it is equivalent (scripts/mutation_equivalent.toml) or flagged as unexplained.
# About 10-15 minutes on the 2-core development machine. Exit 1 if a module is below 90% killed
# or a survivor is unexplained.
set -euo pipefail
cd "$(dirname "$0")/.."
rm -rf mutants
start=$(date +%s)
# mutmut prints a progress line per mutant; keep its summary only.
.venv/bin/mutmut run > /tmp/sumo-acl-mutmut.log 2>&1 || { tail -20 /tmp/sumo-acl-mutmut.log; exit 2; }
seconds=$(( $(date +%s) - start ))
.venv/bin/python scripts/mutation_report.py --seconds "$seconds" --out reports/mutation.md
