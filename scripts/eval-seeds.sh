#!/usr/bin/env bash
# The loop (refine, embedded heuristic reasoner) over several task sets: `spatialcot eval
# tabletop` for each seed and noise sigma, then collision and success rate per sigma over all of
# them. SEEDS, SIGMAS, EPISODES (per level) and BIN may be set in the environment; writes
# out/seeds/SEED_SIGMA.json. Run scripts/build.sh first.
set -euo pipefail
cd "$(dirname "$0")/.."
SEEDS="${SEEDS:-2 11 13 17 23 29 31 37 41 43 47 53}"
SIGMAS="${SIGMAS:-0 0.02 0.05}"
EPISODES="${EPISODES:-10}"
BIN="${BIN:-build/bin/spatialcot}"
mkdir -p out/seeds
for seed in $SEEDS; do
  for sigma in $SIGMAS; do
    "$BIN" eval tabletop --episodes "$EPISODES" --seed "$seed" --noise "$sigma" \
      --json "out/seeds/${seed}_${sigma}.json" > /dev/null 2>&1
  done
done
python3 - "$SEEDS" "$SIGMAS" <<'PY'
import json, sys
seeds, sigmas = sys.argv[1].split(), sys.argv[2].split()
print("| sigma | episodes | CR % | SR % | lowest SR % of one seed |")
print("|---|---|---|---|---|")
for sigma in sigmas:
    n = coll = succ = 0
    lowest = 100.0
    for seed in seeds:
        s = json.load(open(f"out/seeds/{seed}_{sigma}.json"))["summary"]
        n += s["episodes"]
        coll += round(s["collision_rate"] * s["episodes"])
        succ += round(s["success_rate"] * s["episodes"])
        lowest = min(lowest, 100.0 * s["success_rate"])
    print(f"| {sigma} | {n} | {100.0 * coll / n:.1f} | {100.0 * succ / n:.1f} | {lowest:.1f} |")
PY
