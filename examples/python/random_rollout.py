#!/usr/bin/env python3
"""A random-policy rollout of the docking task: DockingVectorEnv steps N environments
on the C++ thread pool with uniformly random actions; prints the finished episodes.

Run: PYTHONPATH=build/python python3 examples/python/random_rollout.py [--envs N] [--steps K] [--funnel on|off]
"""

import argparse

import numpy as np

import safedock


def main():
    """Steps --envs environments --steps times with random actions and prints the finished episodes."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--envs", type=int, default=8, help="environments stepped together")
    parser.add_argument("--steps", type=int, default=120, help="steps of each environment")
    parser.add_argument("--funnel", choices=["on", "off"], default="on", help="the safety filter")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    envs = safedock.DockingVectorEnv(args.envs, funnel=args.funnel == "on")
    rng = np.random.default_rng(args.seed)
    observations, _ = envs.reset(seed=args.seed)
    returns = np.zeros(args.envs)
    finished = []
    for _ in range(args.steps):
        actions = rng.uniform(-1.0, 1.0, size=envs.action_space.shape)
        observations, rewards, terminated, truncated, info = envs.step(actions)
        returns += rewards
        for i in np.flatnonzero(terminated | truncated):
            metrics = info["episode"][int(i)]
            finished.append((returns[i], metrics["violated"], metrics["interventions"]))
            returns[i] = 0.0
    print(f"{len(finished)} episodes finished (funnel {args.funnel}, {args.envs} environments, {args.steps} steps each)")
    for episode_return, violated, interventions in finished:
        print(f"  return {episode_return:9.3f}  violated {bool(violated)!s:5}  interventions {interventions:.0f}")
    assert observations.shape == envs.observation_space.shape


if __name__ == "__main__":
    main()
