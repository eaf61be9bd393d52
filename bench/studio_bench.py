#!/usr/bin/env python3
"""The studio's speed (docs/studio.md, "Speed"): how soon a started studio answers its first page,
how long a page request takes, and a tabletop episode through the API against the same episode
through the command line (`spatialcot run tabletop`), which keeps and writes the same step images.

    python3 bench/studio_bench.py --bin build/bin/spatialcot --tasks 8 --repeats 3

Python's standard library only. Prints medians; the episode figures are per task, paired (API
and CLI alternate), with the ratio API / CLI.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request


def post(base, path, body):
    req = urllib.request.Request(base + path, data=json.dumps(body).encode(), method="POST",
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req) as r:
        return json.load(r)


def run_api(base, task):
    """Starts a table job and reads its event stream to the end; returns (seconds, done)."""
    t0 = time.perf_counter()
    job = post(base, "/api/table/run", {"task": task})
    done = None
    name = None
    with urllib.request.urlopen(base + job["events"]) as stream:
        for raw in stream:
            line = raw.decode().rstrip("\n")
            if line.startswith("event: "):
                name = line[7:]
            elif line.startswith("data: ") and name in ("done", "failed", "cancelled"):
                done = json.loads(line[6:])
    return time.perf_counter() - t0, done


def run_cli(binary, task_path, out_dir):
    t0 = time.perf_counter()
    subprocess.run([binary, "run", "tabletop", task_path, "--json", os.path.join(out_dir, "e.json"),
                    "--frames", os.path.join(out_dir, "frames")],
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default="build/bin/spatialcot")
    ap.add_argument("--tasks", type=int, default=8, help="tabletop tasks (levels 1-4 in turn)")
    ap.add_argument("--repeats", type=int, default=3, help="runs of each task by each way")
    ap.add_argument("--page-requests", type=int, default=50)
    args = ap.parse_args()

    # 1. A started studio's first page: from the process start to the page's last byte.
    t0 = time.perf_counter()
    studio = subprocess.Popen([args.bin, "studio", "--port", "0"], stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, text=True)
    try:
        line = studio.stdout.readline()
        base = line.split("studio: ", 1)[1].strip().rstrip("/")
        with urllib.request.urlopen(base + "/") as r:
            page = r.read()
        first_page_ms = (time.perf_counter() - t0) * 1000.0

        # 2. A page request to a running studio (a new connection each time, as a browser's first).
        page_ms = []
        for _ in range(args.page_requests):
            t = time.perf_counter()
            with urllib.request.urlopen(base + "/") as r:
                r.read()
            page_ms.append((time.perf_counter() - t) * 1000.0)

        # 3. Episodes: the same task through the API and through the CLI, alternating.
        api_s, cli_s, ratios = [], [], []
        with tempfile.TemporaryDirectory() as tmp:
            for k in range(args.tasks):
                task = post(base, "/api/table/task", {"level": 1 + k % 4, "seed": 100 + k})["task"]
                path = os.path.join(tmp, f"task{k}.json")
                with open(path, "w") as f:
                    json.dump(task, f)
                a_runs, c_runs = [], []
                for _ in range(args.repeats):
                    a, done = run_api(base, task)
                    c = run_cli(args.bin, path, tmp)
                    a_runs.append(a)
                    c_runs.append(c)
                a, c = statistics.median(a_runs), statistics.median(c_runs)
                api_s.append(a)
                cli_s.append(c)
                ratios.append(a / c)
                print(f"task {task['id']}: API {a:.3f} s, CLI {c:.3f} s, API/CLI {a / c:.2f}, "
                      f"{done['moves']} moves, success {done['success']}", flush=True)
    finally:
        studio.terminate()
        studio.wait(timeout=30)

    print(f"first page after start: {first_page_ms:.1f} ms ({len(page)} bytes)")
    print(f"page request: median {statistics.median(page_ms):.2f} ms, "
          f"max {max(page_ms):.2f} ms over {len(page_ms)}")
    print(f"episode: API median {statistics.median(api_s):.3f} s, CLI median "
          f"{statistics.median(cli_s):.3f} s, API/CLI median {statistics.median(ratios):.2f} "
          f"(min {min(ratios):.2f}, max {max(ratios):.2f}) over {len(ratios)} tasks")
    return 0


if __name__ == "__main__":
    sys.exit(main())
