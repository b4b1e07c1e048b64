"""A user's safety filter, registered in C++ (examples/user_filter), chosen by name
from Python: the same episodes as the C++ program that registers it."""

import os
import re
import subprocess
import unittest

import safedock

PLUGIN = os.environ.get("SAFEDOCK_JOINT_PD_FILTER", "")
PROGRAM = os.environ.get("SAFEDOCK_RUN_USER_FILTER", "")
SCENARIO = os.path.join(os.environ.get("SAFEDOCK_EXAMPLES", ""), "user_filter", "joint_pd.scenario.yaml")


@unittest.skipUnless(os.path.isfile(PLUGIN) and os.path.isfile(PROGRAM),
                     "SAFEDOCK_JOINT_PD_FILTER / SAFEDOCK_RUN_USER_FILTER not built (run through ctest)")
class UserFilterTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.added = safedock.load_filters(PLUGIN)

    def test_the_library_registers_it(self):
        self.assertEqual(self.added, ["joint_pd"])
        names = [f["name"] for f in safedock.safety_filters()]
        self.assertEqual(names[:4], ["dwell_time_funnel", "funnel", "cbf", "none"])
        self.assertIn("joint_pd", names)
        entry = next(f for f in safedock.safety_filters() if f["name"] == "joint_pd")
        self.assertEqual([s["key"] for s in entry["settings"]], ["kp", "kd"])
        self.assertEqual(entry["settings"][0]["range"], "0 < kp < inf")

    def test_python_runs_the_episodes_the_cpp_program_runs(self):
        out = subprocess.run([PROGRAM, SCENARIO, "2"], check=True, capture_output=True, text=True).stdout
        rows = re.findall(r"episode (\d+): filter (\w+), (\d+) interventions, max \|e1\| (\S+), return (\S+),", out)
        self.assertEqual(len(rows), 2, out)
        scenario = safedock.DockingScenario.load(SCENARIO)
        self.assertEqual(scenario.safety_filter, "joint_pd")
        self.assertEqual(scenario.safety_filter_settings, {"kp": 4.0, "kd": 4.0})
        policy = safedock.UniformRandomPolicy(18, scenario.action_lower, scenario.action_upper)
        for k, name, interventions, max_e1, episode_return in rows:
            summary = safedock.run_episode(scenario, policy, seed=int(k))["summary"]
            self.assertEqual(name, "joint_pd")
            self.assertEqual(summary["filter"], "joint_pd")
            self.assertEqual(len(summary["onsets"]), int(interventions))
            self.assertEqual(summary["max_e1_norm"], float(max_e1))  # %.17g: bit for bit
            self.assertEqual(summary["episode_return"], float(episode_return))

    def test_its_settings_are_checked(self):
        scenario = safedock.DockingScenario()
        scenario.safety_filter = "joint_pd"
        with self.assertRaisesRegex(ValueError, r"safety_filter.kp = -1 is out of range, expected 0 < kp < inf"):
            scenario.safety_filter_settings = {"kp": -1.0}
        with self.assertRaisesRegex(ValueError, r"safety_filter.gain is not a setting .* expected kp, kd"):
            scenario.safety_filter_settings = {"gain": 1.0}
        scenario.safety_filter_settings = {"kd": 0.0}
        self.assertEqual(scenario.safety_filter_settings, {"kp": 4.0, "kd": 0.0})


if __name__ == "__main__":
    unittest.main()
