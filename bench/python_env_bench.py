#!/usr/bin/env python3
"""DockingVectorEnv's throughput against the C++ VectorEnvironment's (docs/performance.md).

Steps 67 docking environments (the default training batch) with the actions
a_j(step k, environment i) = sin(0.9 k + 1.7 i + 0.3 j), computed before timing (the
same as the C++ benchmark's, so both do the same work), resetting each in the step its episode ends,
and reports environment steps per second, interleaved with runs of learning_bench's
BM_DockingVectorStep (the same workload in C++), and prints the ratio of the best
runs (the best run is the one the machine's other load disturbed least).

Run: PYTHONPATH=build/python python3 bench/python_env_bench.py [--threads 2] [--rounds 5] [--bench build/bench/learning_bench]
"""

import argparse
import json
import os
import subprocess
import time

import numpy as np

import safedock

ENVIRONMENTS, STEPS = 67, 60


def make_actions():
    """The benchmark's actions, (STEPS, ENVIRONMENTS, 9): sin(0.9 k + 1.7 i + 0.3 j)."""
    k, i, j = np.meshgrid(np.arange(STEPS), np.arange(ENVIRONMENTS), np.arange(9), indexing="ij")
    return np.sin(0.9 * k + 1.7 * i + 0.3 * j)


def python_steps_per_second(envs, actions, episodes):
    """One timed run of `episodes` 60-step episodes of every environment: environment
    steps per second of wall time and per second of the process's CPU time (all threads)."""
    envs.reset(seed=0)
    wall, cpu = time.perf_counter(), time.process_time()
    for k in range(episodes * STEPS):
        envs.step(actions[k % STEPS])
    steps = episodes * STEPS * ENVIRONMENTS
    return steps / (time.perf_counter() - wall), steps / (time.process_time() - cpu)


def cpp_steps_per_second(bench, threads):
    """One run of BM_DockingVectorStep each way (about 2 s each): (per wall second, per process CPU second)."""
    out = subprocess.run([bench, f"--benchmark_filter=BM_DockingVectorStep/{threads}/", "--benchmark_format=json",
                          "--benchmark_min_time=2"], capture_output=True, text=True, check=True).stdout
    runs = {("real" if "real_time" in b["name"] else "cpu"): b["items_per_second"] for b in json.loads(out)["benchmarks"]}
    return runs["real"], runs["cpu"]


def main():
    """Interleaves --rounds Python and C++ runs and prints the best of each and their ratio."""
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--episodes", type=int, default=10, help="episodes per environment per Python run")
    parser.add_argument("--rounds", type=int, default=5,
                        help="rounds of one Python and one C++ run, interleaved; the best of each is compared")
    parser.add_argument("--bench", default=os.path.join(here, "..", "build", "bench", "learning_bench"))
    args = parser.parse_args()
    envs = safedock.DockingVectorEnv(ENVIRONMENTS, num_threads=args.threads, funnel=True)
    actions = make_actions()
    py, cpp = [], []
    for round_ in range(args.rounds):
        py.append(python_steps_per_second(envs, actions, args.episodes))
        cpp.append(cpp_steps_per_second(args.bench, args.threads))
        print(f"round {round_ + 1}: steps/s of wall time: Python {py[-1][0]:6.0f}, C++ {cpp[-1][0]:6.0f}; "
              f"of CPU time: Python {py[-1][1]:6.0f}, C++ {cpp[-1][1]:6.0f}")
    for column, what in ((0, "wall time"), (1, "CPU time (all threads)")):
        best_py, best_cpp = max(p[column] for p in py), max(c[column] for c in cpp)
        print(f"best of {args.rounds}, per second of {what} ({ENVIRONMENTS} envs, {args.threads} threads): "
              f"DockingVectorEnv {best_py:.0f}, VectorEnvironment {best_cpp:.0f}; ratio Python / C++ {best_py / best_cpp:.3f}")


if __name__ == "__main__":
    main()
