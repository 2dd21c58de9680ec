#!/usr/bin/env bash
# Create .venv and install sumo-acl with its dev tools. torch's CPU build goes in first, so
# that the project's torch range is already met and pip pulls no multi-GB CUDA build.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q torch==2.13.0
.venv/bin/python -m pip install -q -e '.[dev]'
echo "sumo-acl installed in .venv"
