"""Trained policies: a checkpoint written by `safedock train` loads in Python, acts,
and runs in run_episode with the return `safedock evaluate` reports for it."""

import json
import os
import unittest

import numpy as np

import safedock
from support import TempFolder, program, run

TINY_TRAINING = """iterations: 1
num_environments: 2
steps_per_environment: 60
evaluate_every: 0
evaluation_episodes: 1
hidden: [8, 8]
"""


class TrainedPolicyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls._folder = TempFolder()
        folder = cls._folder.__enter__()
        config = os.path.join(folder, "tiny.yaml")
        with open(config, "w") as f:
            f.write(TINY_TRAINING)
        run([program("SAFEDOCK_CLI"), "train", "--config", config, "--out", os.path.join(folder, "run"), "--threads", "1"])
        cls.checkpoint = os.path.join(folder, "run", "checkpoints", "iteration_000001.ckpt")
        run([program("SAFEDOCK_CLI"), "evaluate", "--policy", cls.checkpoint, "--deterministic", "--episodes", "1",
             "--threads", "1", "--out", os.path.join(folder, "eval")])
        with open(os.path.join(folder, "eval", "summary.json")) as f:
            cls.evaluation = json.load(f)["episodes"][0]

    @classmethod
    def tearDownClass(cls):
        cls._folder.__exit__(None, None, None)

    def test_load_and_act(self):
        trained = safedock.TrainedPolicy.load(self.checkpoint)
        self.assertEqual((trained.observation_size, trained.action_size, trained.iteration), (37, 9, 1))
        self.assertEqual(trained.observation, "full")
        env = safedock.DockingEnv()
        obs, _ = env.reset(seed=0)
        action = trained.act(obs)
        self.assertEqual(action.shape, (9,))
        self.assertTrue(np.all(np.abs(action) <= 1.0))
        scaled = trained.act(obs, normalized=False)
        lower, upper = trained.scenario.action_lower, trained.scenario.action_upper
        np.testing.assert_allclose(scaled, lower + (action + 1) / 2 * (upper - lower), rtol=0, atol=1e-12)
        np.testing.assert_array_equal(trained.policy.act(obs), scaled)
        with self.assertRaisesRegex(ValueError, r"observation has shape \(18,\); expected \(37,\)"):
            trained.act(np.zeros(18))

    def test_run_episode_from_the_checkpoint_matches_safedock_evaluate(self):
        result = safedock.run_episode(policy=self.checkpoint, seed=self.evaluation["seed"])
        summary = result["summary"]
        self.assertEqual(summary["episode_return"], self.evaluation["return"])
        self.assertEqual(summary["max_e1_norm"], self.evaluation["max_e1_norm"])
        self.assertEqual(len(summary["onsets"]), self.evaluation["interventions"])

    def test_a_bad_checkpoint_is_named(self):
        with TempFolder() as folder:
            path = os.path.join(folder, "broken.ckpt")
            with open(path, "w") as f:
                f.write("not a checkpoint\n")
            with self.assertRaisesRegex((RuntimeError, ValueError), "broken.ckpt"):
                safedock.TrainedPolicy.load(path)
        with self.assertRaisesRegex((RuntimeError, ValueError), "missing.ckpt"):
            safedock.TrainedPolicy.load("/nonexistent/missing.ckpt")


if __name__ == "__main__":
    unittest.main()
