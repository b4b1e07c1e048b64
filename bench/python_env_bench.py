#!/usr/bin/env python3
"""DockingVectorEnv's throughput against the C++ VectorEnvironment's (docs/performance.md).

Steps 67 docking environments (the default training batch) with the actions
a_j(step k, environment i) = sin(0.9 k + 1.7 i + 0.3 j), computed before timing (the
same as the C++ benchmark's, so both do the same work), resetting each in the step its episode ends,
and reports environment steps per second; then runs learning_bench's
BM_DockingVectorStep (the same workload in C++) and prints the ratio.

Run: PYTHONPATH=build/python python3 bench/python_env_bench.py [--threads 2] [--episodes 20] [--bench build/bench/learning_bench]
"""

import argparse
import json
import os
import subprocess
import time

import numpy as np

import safedock

ENVIRONMENTS, STEPS = 67, 60


def python_steps_per_second(threads, episodes, repeats):
    envs = safedock.DockingVectorEnv(ENVIRONMENTS, num_threads=threads, funnel=True)
    k, i, j = np.meshgrid(np.arange(STEPS), np.arange(ENVIRONMENTS), np.arange(9), indexing="ij")
    actions = np.sin(0.9 * k + 1.7 * i + 0.3 * j)
    best = 0.0
    for _ in range(repeats):
        envs.reset(seed=0)
        start = time.perf_counter()
        for k in range(episodes * STEPS):
            envs.step(actions[k % STEPS])
        best = max(best, episodes * STEPS * ENVIRONMENTS / (time.perf_counter() - start))
    return best


def cpp_steps_per_second(bench, threads, repeats):
    out = subprocess.run([bench, f"--benchmark_filter=BM_DockingVectorStep/{threads}/", "--benchmark_format=json",
                          f"--benchmark_repetitions={repeats}", "--benchmark_min_time=2"],
                         capture_output=True, text=True, check=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    return max(b["items_per_second"] for b in runs)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--episodes", type=int, default=20, help="episodes per environment per repeat")
    parser.add_argument("--repeats", type=int, default=3, help="the best of this many runs is reported")
    parser.add_argument("--bench", default=os.path.join(here, "..", "build", "bench", "learning_bench"))
    args = parser.parse_args()
    py = python_steps_per_second(args.threads, args.episodes, args.repeats)
    cpp = cpp_steps_per_second(args.bench, args.threads, args.repeats)
    print(f"DockingVectorEnv (Python): {py:10.0f} environment steps/s ({ENVIRONMENTS} envs, {args.threads} threads)")
    print(f"VectorEnvironment (C++):   {cpp:10.0f} environment steps/s")
    print(f"ratio Python / C++: {py / cpp:.3f}")


if __name__ == "__main__":
    main()
