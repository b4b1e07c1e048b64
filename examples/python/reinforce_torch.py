#!/usr/bin/env python3
"""REINFORCE with a learned baseline in PyTorch over DockingVectorEnv, as a user would
write it: a Gaussian policy on the 37 observations, whole 60-step episodes from N
environments per iteration, discounted returns, advantage = return - V(obs).

Run: PYTHONPATH=build/python python3 examples/python/reinforce_torch.py [--iterations K] [--envs N]
Exits with 77 (ctest: skipped) if PyTorch cannot be imported.
"""

import argparse
import sys

import numpy as np

import safedock

try:
    import torch
    from torch import nn
except ImportError:
    print("PyTorch is not importable: skipped")
    sys.exit(77)


def mlp(inputs, outputs):
    """A [64, 64] tanh network."""
    return nn.Sequential(nn.Linear(inputs, 64), nn.Tanh(), nn.Linear(64, 64), nn.Tanh(), nn.Linear(64, outputs))


def main():
    """Trains for --iterations iterations of --envs whole episodes each, printing the mean return."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=50)
    parser.add_argument("--envs", type=int, default=16)
    parser.add_argument("--gamma", type=float, default=0.9)
    args = parser.parse_args()

    torch.manual_seed(0)
    envs = safedock.DockingVectorEnv(args.envs, funnel=True)
    obs_size, act_size = envs.single_observation_space.shape[0], envs.single_action_space.shape[0]
    policy, value = mlp(obs_size, act_size), mlp(obs_size, 1)
    log_std = nn.Parameter(torch.full((act_size,), -0.5))
    optimizer = torch.optim.Adam([*policy.parameters(), *value.parameters(), log_std], lr=3e-4)
    horizon = int(round(envs.config.scenario.horizon / envs.config.scenario.policy_period))

    for iteration in range(args.iterations):
        obs, _ = envs.reset(seed=iteration * args.envs)
        observations, actions, rewards, alive = [], [], [], []
        running = np.ones(args.envs, dtype=bool)  # until each environment's first episode ends
        for _ in range(horizon):
            o = torch.as_tensor(obs, dtype=torch.float32)
            with torch.no_grad():
                a = torch.distributions.Normal(policy(o), log_std.exp()).sample()
            obs, r, terminated, truncated, _ = envs.step(a.clamp(-1, 1).numpy().astype(np.float64))
            observations.append(o), actions.append(a), rewards.append(r * running), alive.append(running.copy())
            running &= ~(terminated | truncated)
        returns, g = [], np.zeros(args.envs)
        for r in reversed(rewards):
            g = r + args.gamma * g
            returns.insert(0, g)
        o, a = torch.stack(observations), torch.stack(actions)
        ret = torch.as_tensor(np.array(returns), dtype=torch.float32)
        mask = torch.as_tensor(np.array(alive), dtype=torch.float32)
        v = value(o).squeeze(-1)
        advantage = (ret - v).detach()
        log_prob = torch.distributions.Normal(policy(o), log_std.exp()).log_prob(a).sum(-1)
        loss = -(log_prob * advantage * mask).sum() / mask.sum() + ((ret - v) ** 2 * mask).sum() / mask.sum()
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        print(f"iteration {iteration + 1:3d}: mean return {np.sum(rewards, axis=0).mean():8.3f}  loss {loss.item():9.4f}")


if __name__ == "__main__":
    main()
