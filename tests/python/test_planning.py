"""plan(): the same reference as `safedock plan` for the same settings, usable as a
scenario's reference, and clear errors."""

import json
import os
import unittest

import numpy as np

import safedock
from support import TempFolder, program, run


def without_timings(yaml_text):
    return [line for line in yaml_text.splitlines() if not line.strip().startswith("times:")]


class PlanTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.plan = safedock.plan(iterations=2000, seed=3)

    def test_equals_the_command_line_planner(self):
        with TempFolder() as folder:
            path = os.path.join(folder, "ref.yaml")
            run([program("SAFEDOCK_CLI"), "plan", "--iterations", "2000", "--seed", "3", "--out", path], cwd=folder)
            with open(path) as f:
                self.assertEqual(without_timings(self.plan["reference_yaml"]), without_timings(f.read()))

    def test_certificate_and_samples(self):
        plan = self.plan
        self.assertTrue(plan["certificate"]["certified"])
        self.assertGreater(plan["certificate"]["min_slack"], 0.0)
        reference = plan["reference"]
        n = len(reference["t"])
        self.assertEqual(reference["y_ref"].shape, (n, 9))  # y: 6 body coordinates, then the 3 joints
        self.assertAlmostEqual(reference["t"][-1], 30.0)
        joints = reference["y_ref"][:, 6:]
        np.testing.assert_allclose(joints[0], plan["start"], atol=1e-9)
        np.testing.assert_allclose(joints[-1], plan["goal"], atol=1e-9)
        # the velocity samples integrate to the displacement (trapezoid rule, 0.05 s)
        displacement = np.trapz(reference["y_ref_dot"][:, 6:], reference["t"], axis=0)
        np.testing.assert_allclose(displacement, plan["goal"] - plan["start"], atol=1e-4)

    def test_the_reference_drives_a_scenario(self):
        with TempFolder() as folder:
            path = os.path.join(folder, "ref.yaml")
            with open(path, "w") as f:
                f.write(self.plan["reference_yaml"])
            scenario = safedock.DockingScenario()
            scenario.reference = path
            scenario.horizon = 30.0
            summary = safedock.run_episode(scenario)["summary"]
            self.assertFalse(summary["violated"])

    def test_a_planned_scenario_reports_its_clearance_as_the_command_line_does(self):
        with TempFolder() as folder:
            path = os.path.join(folder, "ref.yaml")
            run([program("SAFEDOCK_CLI"), "plan", "--iterations", "2000", "--seed", "3", "--out", path], cwd=folder)
            scenario_path = os.path.join(folder, "ref.scenario.yaml")
            run([program("SAFEDOCK_CLI"), "simulate", "--config", scenario_path, "--policy", "zero", "--episodes", "1",
                 "--out", os.path.join(folder, "sim")])
            with open(os.path.join(folder, "sim", "summary.json")) as f:
                cli = json.load(f)["episodes"][0]
            summary = safedock.run_episode(safedock.DockingScenario.load(scenario_path))["summary"]
            self.assertEqual(summary["min_target_distance"], cli["min_target_distance"])
            self.assertEqual(summary["min_clearance"], cli["min_clearance"])
            self.assertEqual(summary["collided"], cli["collided"])
            self.assertGreater(summary["min_target_distance"], 0.0)
            # The environment on the planned training config reports them among its episode metrics.
            env = safedock.DockingEnv(os.path.join(folder, "ref.train.yaml"))
            env.reset(seed=0)
            info = {}
            done = False
            while not done:
                _, _, terminated, truncated, info = env.step(np.zeros(9))
                done = terminated or truncated
            self.assertEqual(info["episode"]["collided"], 0.0)
            self.assertGreater(info["episode"]["min_target_distance"], 0.0)
        # The paper reference has no scene: nothing is reported.
        self.assertNotIn("collided", safedock.run_episode()["summary"])

    def test_errors(self):
        with self.assertRaisesRegex(ValueError, r"goal \(theta1, psi1, theta2\) \[rad\] has shape \(2,\); expected \(3,\)"):
            safedock.plan(goal=[0.0, 1.0])
        with self.assertRaisesRegex((ValueError, RuntimeError), "missing_scene.yaml"):
            safedock.plan(scene="/nonexistent/missing_scene.yaml")


if __name__ == "__main__":
    unittest.main()
