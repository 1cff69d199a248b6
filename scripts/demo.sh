#!/usr/bin/env bash
# README command 1: set up, then fly the paper's hover experiment (seed 000 Fig 14)
# with nested saturations in lockstep; writes bags/hover_ns/{bag/,plot.png,summary.yaml}.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
# --force: bags/hover_ns is the reference run directory this command regenerates.
python -m x4_tools.run scenarios/hover_ns.yaml --force "$@"
