#!/usr/bin/env python3
"""Summarize `spatialcot path --json` outputs in the columns of solvers_path_bench.

    path_summary.py NAME OUT.json [OUT.json ...]

prints one markdown row for all the queries of the files together: solved, mean and max length /
scenario optimum (the exact grid length), how many shorter / longer, median / p90 / max wall ms.
"""
import json
import sys


def percentile(values, p):
    if not values:
        return 0.0
    v = sorted(values)
    return v[min(len(v) - 1, int(p * (len(v) - 1) + 0.5))]


def main():
    name, files = sys.argv[1], sys.argv[2:]
    queries = []
    for f in files:
        with open(f) as fh:
            queries += json.load(fh)["queries"]
    ratios = [q["ratio"] for q in queries if q["status"] == "exact" and "ratio" in q]
    solved = sum(1 for q in queries if q["status"] == "exact")
    times = [q["time_ms"] for q in queries]
    shorter = sum(1 for r in ratios if r < 1 - 1e-9)
    longer = sum(1 for r in ratios if r > 1 + 1e-9)
    mean = sum(ratios) / len(ratios) if ratios else 0.0
    print(f"| {name} | {solved}/{len(queries)} | {mean:.4f} | {max(ratios, default=0):.4f} | "
          f"{shorter} / {longer} | {percentile(times, 0.5):.1f} | {percentile(times, 0.9):.1f} | "
          f"{max(times, default=0):.1f} |")


if __name__ == "__main__":
    main()
