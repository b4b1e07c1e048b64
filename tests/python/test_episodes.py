"""run_episode: trajectories and summaries, policies given as None, a library Policy
or a Python callable, and errors a policy raises."""

import unittest

import numpy as np

import safedock


class RunEpisodeTest(unittest.TestCase):
    def test_zero_policy_three_ways_agree(self):
        scenario = safedock.DockingScenario()
        scenario.horizon = 20.0
        none = safedock.run_episode(scenario, None, seed=0)
        library = safedock.run_episode(scenario, safedock.ZeroPolicy(18, 9), seed=0)
        python = safedock.run_episode(scenario, lambda obs: np.zeros(9), seed=0)
        for other in (library, python):
            self.assertEqual(other["summary"]["episode_return"], none["summary"]["episode_return"])
            np.testing.assert_array_equal(other["trajectory"]["x"], none["trajectory"]["x"])

    def test_trajectory_columns_and_summary(self):
        scenario = safedock.DockingScenario()
        scenario.horizon = 10.0
        result = safedock.run_episode(scenario, seed=3)
        trajectory, summary = result["trajectory"], result["summary"]
        self.assertEqual(set(trajectory), {"t", *safedock.log_columns()})
        t = trajectory["t"]
        self.assertEqual(t[0], 0.0)
        self.assertAlmostEqual(t[-1], 10.0)
        np.testing.assert_allclose(np.diff(t), scenario.log_period, rtol=1e-9)
        self.assertEqual(summary["end_time"], 10.0)
        self.assertFalse(summary["violated"])
        self.assertEqual(summary["policy_steps"], 10)
        # the logged |e1| never exceeds the reported maximum
        self.assertLessEqual(trajectory["e1_norm"].max(), summary["max_e1_norm"])

    def test_return_equals_the_environments_for_the_same_actions(self):
        # A zero normalised action is u_RL = 0 for the seed's symmetric bounds.
        env = safedock.DockingEnv(observation="seed")
        env.reset(seed=0)
        total, done = 0.0, False
        while not done:
            _, reward, terminated, truncated, _ = env.step(np.zeros(9))
            total += reward
            done = terminated or truncated
        result = safedock.run_episode(env.scenario, None, seed=0)
        self.assertAlmostEqual(result["summary"]["episode_return"], total, delta=1e-6 * abs(total))

    def test_policy_errors_reach_python(self):
        def broken(obs):
            raise KeyError("no action today")

        with self.assertRaisesRegex(KeyError, "no action today"):
            safedock.run_episode(None, broken)
        with self.assertRaisesRegex(ValueError, r"the policy's action has shape \(2,\); expected \(9,\)"):
            safedock.run_episode(None, lambda obs: np.zeros(2))
        with self.assertRaisesRegex(ValueError, "the policy's action holds nan"):
            safedock.run_episode(None, lambda obs: np.full(9, np.nan))
        with self.assertRaisesRegex(ValueError, r"the policy maps 37 -> 9; expected 18 -> 9"):
            safedock.run_episode(None, safedock.ZeroPolicy(37, 9))
        with self.assertRaisesRegex(ValueError, "expected None, a safedock.Policy"):
            safedock.run_episode(None, 42)

    def test_full_observation_reaches_a_callable(self):
        seen = []

        def record(obs):
            seen.append(obs.shape)
            return np.zeros(9)

        scenario = safedock.DockingScenario()
        scenario.horizon = 3.0
        safedock.run_episode(scenario, record, observation="full")
        self.assertEqual(seen, [(37,)] * 4)  # sampled at t = 0, 1, 2 and at the horizon 3


if __name__ == "__main__":
    unittest.main()
