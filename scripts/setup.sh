#!/usr/bin/env bash
# Create .venv and install sumo-acl with its dev tools, Ray (for `sumo-acl sweep`),
# stable-baselines3 (for `sumo-acl train --learner sb3`) and the documentation tools (docs/).
# torch's CPU build goes in first, so that the project's torch range is already met and pip
# pulls no multi-GB CUDA build.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q torch==2.13.0
.venv/bin/python -m pip install -q -e '.[dev,ray,sb3,docs]'
# Xvfb gives the test of render_mode="human" (sumo-gui) a virtual display.
if ! command -v Xvfb >/dev/null; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    apt-get update -qq && apt-get install -y -qq xvfb >/dev/null
  else
    echo "note: install Xvfb (Debian: apt-get install xvfb) for the sumo-gui test" >&2
  fi
fi
echo "sumo-acl installed in .venv"
