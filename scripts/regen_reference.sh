#!/usr/bin/env bash
# Regenerate the committed reference runs (bags/<scenario>/: bag, plot, summary) from the
# current code, so they never drift from it. Lockstep bags are byte-identical whenever the
# models are unchanged; the summaries also hold this machine's wall times.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
for s in hover_ns hover_lqr roll_ns; do
  python -m x4_tools.run "scenarios/$s.yaml" --force --quiet
done
