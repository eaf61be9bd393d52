#!/usr/bin/env bash
# The main job: installs what is missing, builds (Release) and runs a short closed-loop
# evaluation on the embedded heuristic reasoner — every mode of the paper's ablation (direct,
# rationale, refine) at noise sigma 0, 0.02, 0.05, 0.1 — writing out/demo/report.md with its
# figures and out/demo/eval.json; then a short object-goal navigation evaluation in the ProcTHOR
# tiny-val houses (ours and every baseline on the same episodes), writing out/demo/objectnav.md
# and out/demo/objectnav.json. EPISODES (per level), NAV_EPISODES and SEED may be set in the
# environment.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
mkdir -p out/demo
build/bin/spatialcot eval tabletop --ablation --episodes "${EPISODES:-4}" --seed "${SEED:-1}" \
  --levels 1,2,3,4 --json out/demo/eval.json --report out/demo/report.md --illustrate 1
build/bin/spatialcot eval objectnav --houses data/houses/procthor/tiny-val.jsonl.gz \
  --episodes "${NAV_EPISODES:-4}" --seed "${SEED:-1}" --json out/demo/objectnav.json \
  --report out/demo/objectnav.md --illustrate 2
echo "reports: out/demo/report.md, out/demo/objectnav.md"
