#!/usr/bin/env bash
# The main job: installs what is missing, builds (Release) and runs a short closed-loop
# evaluation on the embedded heuristic reasoner — every mode of the paper's ablation (direct,
# rationale, refine) at noise sigma 0, 0.02, 0.05, 0.1 — writing out/demo/report.md with its
# figures and out/demo/eval.json. EPISODES (per level) and SEED may be set in the environment.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
mkdir -p out/demo
build/bin/spatialcot eval tabletop --ablation --episodes "${EPISODES:-4}" --seed "${SEED:-1}" \
  --levels 1,2,3,4 --json out/demo/eval.json --report out/demo/report.md --illustrate 1
echo "report: out/demo/report.md"
