"""DockingScenario and TrainingConfig from Python: YAML round trips, edited fields,
files, dicts and the readers' messages."""

import os
import unittest

import numpy as np

import safedock
from support import TempFolder


class ScenarioTest(unittest.TestCase):
    def test_default_is_the_seeds_and_round_trips_through_yaml(self):
        s = safedock.DockingScenario()
        self.assertTrue(s.funnel_enabled)
        self.assertEqual(s.safety_filter, "dwell_time_funnel")
        text = s.to_yaml()
        self.assertEqual(safedock.DockingScenario.from_yaml(text).to_yaml(), text)
        self.assertEqual(safedock.DockingScenario.from_yaml(text), s)

    def test_edited_fields_reach_the_yaml_and_back(self):
        s = safedock.DockingScenario()
        s.horizon = 30.0
        s.safety_filter = "cbf"
        s.action_upper = np.full(9, 0.5)
        state = np.zeros(18)
        state[6] = 0.01
        s.initial_state = state
        back = safedock.DockingScenario.from_yaml(s.to_yaml())
        self.assertEqual(back.horizon, 30.0)
        self.assertEqual(back.safety_filter, "cbf")
        np.testing.assert_array_equal(back.action_upper, np.full(9, 0.5))
        np.testing.assert_array_equal(back.initial_state, state)
        self.assertNotEqual(back, safedock.DockingScenario())
        s.funnel_enabled = False  # the format writes the filter as "none" then
        self.assertFalse(safedock.DockingScenario.from_yaml(s.to_yaml()).funnel_enabled)

    def test_save_and_load_a_file(self):
        s = safedock.DockingScenario()
        s.dwell_time = 2.5
        with TempFolder() as folder:
            path = os.path.join(folder, "scenario.yaml")
            s.save(path)
            self.assertEqual(safedock.DockingScenario.load(path), s)

    def test_dict_round_trip(self):
        d = safedock.DockingScenario().to_dict()
        d["horizon"] = 12.0
        d["plant"]["body_mass"] = 250.0  # nested as in the YAML
        back = safedock.DockingScenario.from_dict(d)
        self.assertEqual(back.horizon, 12.0)
        self.assertEqual(back.to_dict()["plant"]["body_mass"], 250.0)
        self.assertEqual(safedock.DockingScenario.from_dict(back.to_dict()), back)

    def test_bad_yaml_names_the_file_line_and_key(self):
        with TempFolder() as folder:
            path = os.path.join(folder, "bad.yaml")
            with open(path, "w") as f:
                f.write("horizon: 60\nnot_a_key: 1\n")
            with self.assertRaisesRegex(ValueError, r"bad\.yaml:2: unknown key 'not_a_key'"):
                safedock.DockingScenario.load(path)
        with self.assertRaisesRegex(ValueError, r"s\.yaml:1: horizon = 'abc' is not a number"):
            safedock.DockingScenario.from_yaml("horizon: abc\n", "s.yaml")

    def test_bad_field_values_are_refused(self):
        s = safedock.DockingScenario()
        with self.assertRaisesRegex(ValueError, r"action_lower has shape \(3,\); expected \(9,\)"):
            s.action_lower = [0.0, 0.0, 0.0]
        with self.assertRaisesRegex(ValueError, "nan"):
            s.initial_state = np.full(18, np.nan)
        with self.assertRaisesRegex(ValueError, "expected dwell_time_funnel, funnel, cbf or none"):
            s.safety_filter = "magic"
        s.horizon = -1.0
        with self.assertRaisesRegex(ValueError, "horizon"):
            s.validate()

    def test_every_yaml_key_of_the_scenario_is_a_property(self):
        fields = safedock.DockingScenario.fields()
        keys = [f["key"] for f in fields]
        self.assertEqual(len(keys), 35)
        self.assertEqual(keys[:2], ["funnel.phi.type", "funnel.phi.value"])
        names = {f["key"]: f["name"] for f in fields if f["name"] != f["key"].replace(".", "_")}
        self.assertEqual(names, {"activation.lambda": "lambda_", "activation.dwell_time": "dwell_time",
                                 "policy.action_lower": "action_lower", "policy.action_upper": "action_upper",
                                 "integrator.scheme": "integrator", "actuators.input_limit": "input_limit"})
        s = safedock.DockingScenario()
        for f in fields:
            self.assertIn(f"YAML key '{f['key']}'", getattr(safedock.DockingScenario, f["name"]).__doc__)
            value = getattr(s, f["name"])
            if isinstance(value, np.ndarray):
                np.testing.assert_array_equal(value, f["default"], f["key"])
            else:
                self.assertEqual(value, f["default"], f["key"])
        s.integrator_rtol = 1e-9
        s.plant_body_mass = 330.0
        s.measurement_noise_period = 0.02
        s.funnel_phi_type = "exponential"
        s.plant_shoulder = [0.5, 0.0, 0.25]
        text = s.to_yaml()
        for line in ("  rtol: 1.0e-09  #", "  body_mass: 330.0  #", "  period: 0.02  #", "    type: exponential  #",
                     "  shoulder: [0.5, 0.0, 0.25]  #"):
            self.assertIn("\n" + line, text)
        self.assertEqual(safedock.DockingScenario.from_yaml(text), s)

    def test_scenario_properties_check_names_at_once_and_ranges_in_validate(self):
        s = safedock.DockingScenario()
        with self.assertRaisesRegex(ValueError, "integrator.scheme = 'euler' is not a valid scheme"):
            s.integrator = "euler"
        with self.assertRaisesRegex(TypeError, r"DockingScenario\.horizon takes a number, got str"):
            s.horizon = "long"
        s.plant_body_mass = -1.0  # as when the scenario is used: validate() refuses it
        with self.assertRaisesRegex(ValueError, r"plant\.body_mass = -1 is out of range, expected 0 < body_mass < inf"):
            s.validate()

    def test_training_config_round_trip_and_fields(self):
        c = safedock.TrainingConfig()
        c.observation = "seed"
        c.exit_test = "continuous"
        c.num_environments = 5
        c.hidden = [32, 16]
        back = safedock.TrainingConfig.from_yaml(c.to_yaml())
        self.assertEqual(back.to_yaml(), c.to_yaml())
        self.assertEqual((back.observation, back.exit_test, back.num_environments, back.hidden),
                         ("seed", "continuous", 5, [32, 16]))
        with self.assertRaisesRegex(ValueError, r"c\.yaml:1: .*num_environments"):
            safedock.TrainingConfig.from_yaml("num_environments: 0\n", "c.yaml")

    def test_every_yaml_key_of_the_training_config_is_a_property(self):
        fields = safedock.TrainingConfig.fields()
        keys = [f["key"] for f in fields]
        self.assertEqual(keys[:4], ["scenario", "observation", "violation_test", "iterations"])
        self.assertEqual(len(keys), 26)
        # Three names differ from their keys: the scenario object, a keyword, the environments' name.
        names = {f["key"]: f["name"] for f in fields if f["name"] != f["key"]}
        self.assertEqual(names, {"scenario": "scenario_file", "lambda": "gae_lambda", "violation_test": "exit_test"})
        c = safedock.TrainingConfig()
        for f in fields:
            self.assertEqual(getattr(c, f["name"]), f["default"], f["key"])
            self.assertIn(f"YAML key '{f['key']}'", getattr(safedock.TrainingConfig, f["name"]).__doc__)
        # Each set value reaches the YAML under its key.
        c.kl_coeff = 0.25
        c.activation = "relu"
        c.normalize_observations = True
        c.seed = 2**64 - 1
        c.gae_lambda = 0.5
        text = c.to_yaml()
        for line in ("kl_coeff: 0.25 ", "activation: relu ", "normalize_observations: true ",
                     "seed: 18446744073709551615 ", "lambda: 0.5 "):
            self.assertIn("\n" + line, text)
        back = safedock.TrainingConfig.from_yaml(text)
        self.assertEqual([getattr(back, f["name"]) for f in fields], [getattr(c, f["name"]) for f in fields])

    def test_training_config_properties_refuse_bad_values_at_once(self):
        c = safedock.TrainingConfig()
        with self.assertRaisesRegex(ValueError, r"^TrainingConfig\.gamma: gamma = 1\.5 is out of range, expected 0 <= gamma <= 1$"):
            c.gamma = 1.5
        with self.assertRaisesRegex(ValueError, "hidden has 17 layer widths, expected 1 to 16"):
            c.hidden = [8] * 17
        with self.assertRaisesRegex(ValueError, "activation = 'sigmoid' is not a valid activation, expected tanh or relu"):
            c.activation = "sigmoid"
        with self.assertRaisesRegex(TypeError, r"TrainingConfig\.iterations takes an integer, got float"):
            c.iterations = 2.5
        with self.assertRaisesRegex(TypeError, r"TrainingConfig\.standardize_advantages takes True or False, got int"):
            c.standardize_advantages = 1
        with self.assertRaisesRegex(TypeError, r"TrainingConfig\.seed takes an integer >= 0"):
            c.seed = -1
        self.assertEqual((c.gamma, c.hidden, c.activation, c.iterations), (0.9, [256, 256], "tanh", 500))


if __name__ == "__main__":
    unittest.main()
