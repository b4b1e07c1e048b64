"""Diagrams from Python (examples/python/wiring_a_diagram.py): the primitives'
mass-spring-damper against its closed form, the hand-built docking loop against the
library's (run_episode), and the builder's errors."""

import os
import sys
import unittest

import numpy as np

import safedock

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python"))
import wiring_a_diagram as example  # noqa: E402


class DiagramTest(unittest.TestCase):
    def test_mass_spring_damper_matches_the_closed_form(self):
        diagram = example.build_mass_spring_damper()
        simulator = safedock.Simulator(diagram, integrator="arkode-erk", rtol=1e-10, atol=1e-12)
        for t in (0.5, 3.0, 10.0):
            simulator.AdvanceTo(t)
            self.assertEqual(simulator.get_context().time, t)
            x = diagram.get_output_port(0).Eval(simulator.get_context())[0]
            self.assertAlmostEqual(x, example.mass_spring_damper_exact(t), delta=1e-7)

    def test_hand_built_docking_loop_matches_the_librarys(self):
        scenario = safedock.DockingScenario()
        scenario.horizon = 20.0
        state, largest_e1 = example.simulate_docking_loop(scenario)
        episode = safedock.run_episode(scenario, None, seed=0)
        trajectory = episode["trajectory"]
        names = safedock.log_columns()[:18]
        final = np.array([trajectory[n][-1] for n in names])
        self.assertEqual(trajectory["t"][-1], 20.0)
        # Two diagrams (the library's has more blocks and states): equal up to the tolerances.
        np.testing.assert_allclose(state, final, rtol=0, atol=1e-5)
        self.assertLessEqual(largest_e1, episode["summary"]["max_e1_norm"] + 1e-6)

    def test_block_objects_outlive_the_builders_name(self):
        builder = safedock.DiagramBuilder("keep")
        gain = builder.AddSystem(safedock.Gain, 3.0, 2, "g")
        source = builder.AddSystem(safedock.ConstantVectorSource, [1.0, -2.0], "c")
        builder.Connect(source, gain)
        builder.ExportOutput(gain.get_output_port(0), "y")
        diagram = builder.Build()
        del builder
        context = diagram.CreateDefaultContext()
        np.testing.assert_array_equal(diagram.get_output_port(0).Eval(context), [3.0, -6.0])
        self.assertEqual(gain.GetSystemPathname(), "keep/g")

    def test_builder_errors_name_the_ports(self):
        builder = safedock.DiagramBuilder("bad")
        gain = builder.AddSystem(safedock.Gain, 1.0, 2, "g")
        source = builder.AddSystem(safedock.ConstantVectorSource, [1.0, 2.0, 3.0], "c")
        with self.assertRaisesRegex(ValueError, "size"):
            builder.Connect(source.get_output_port(0), gain.get_input_port(0))
        with self.assertRaisesRegex((ValueError, RuntimeError), "g"):
            builder.Build()  # g's input is neither connected nor exported
        with self.assertRaisesRegex(TypeError, "is not a block DiagramBuilder can add"):
            safedock.DiagramBuilder().AddSystem(int)
        with self.assertRaisesRegex(ValueError, "initial holds nan"):
            safedock.DiagramBuilder().AddSystem(safedock.Integrator, [np.nan])
        with self.assertRaises(TypeError):
            safedock.Gain(1.0, 1)  # blocks are made inside a builder


if __name__ == "__main__":
    unittest.main()
