#!/usr/bin/env python3
"""Wiring a diagram from Python, as docs/writing-a-block.md does in C++.

1. A mass-spring-damper m x'' + c x' + k x = force under the feedback force = -2 x,
   built from the library's primitives (two Integrators, Gains and an Adder), then
   simulated and compared with its closed-form solution.
2. The seed's guarded docking loop by hand: SatellitePlant, the paper's reference,
   FunnelController, DwellTimeActivation, FunnelBlend and a SampledPolicy, simulated
   for one episode.

Run: PYTHONPATH=build/python python3 examples/python/wiring_a_diagram.py
"""

import math

import numpy as np

import safedock

MASS, STIFFNESS, DAMPING, KP = 1.0, 4.0, 0.3, 2.0


def build_mass_spring_damper(x0=0.3, v0=0.0):
    """The closed loop m x'' = -k x - c x' - KP x as a diagram with output 'x'."""
    builder = safedock.DiagramBuilder("loop")
    velocity = builder.AddSystem(safedock.Integrator, [v0], "velocity")   # v' = a
    position = builder.AddSystem(safedock.Integrator, [x0], "position")   # x' = v
    spring = builder.AddSystem(safedock.Gain, -STIFFNESS / MASS, 1, "spring")
    damper = builder.AddSystem(safedock.Gain, -DAMPING / MASS, 1, "damper")
    kp = builder.AddSystem(safedock.Gain, -KP / MASS, 1, "kp")             # the feedback force / m
    acceleration = builder.AddSystem(safedock.Adder, 3, 1, "acceleration")
    builder.Connect(velocity, position)
    builder.Connect(position.get_output_port(0), spring.get_input_port(0))
    builder.Connect(position.get_output_port(0), kp.get_input_port(0))
    builder.Connect(velocity.get_output_port(0), damper.get_input_port(0))
    for i, block in enumerate((spring, damper, kp)):
        builder.Connect(block.get_output_port(0), acceleration.get_input_port(i))
    builder.Connect(acceleration, velocity)
    builder.ExportOutput(position.get_output_port(0), "x")
    return builder.Build()


def mass_spring_damper_exact(t, x0=0.3):
    """The closed-form x(t) of the under-damped loop above (v(0) = 0)."""
    decay = DAMPING / (2 * MASS)
    omega = math.sqrt((STIFFNESS + KP) / MASS - decay**2)
    return math.exp(-decay * t) * (x0 * math.cos(omega * t) + x0 * decay / omega * math.sin(omega * t))


def build_docking_loop(scenario, policy=None):
    """The dwell-time funnel loop of `scenario` with `policy` (None: zero) observing the
    plant state; exports the plant state as 'state' and |e1| as 'e1_norm'."""
    builder = safedock.DiagramBuilder("hand_built_docking")
    plant = builder.AddSystem(safedock.SatellitePlant, scenario)
    reference = builder.AddSystem(safedock.TrajectorySource, scenario)
    funnel = builder.AddSystem(safedock.FunnelController, 9, scenario)
    activation = builder.AddSystem(safedock.DwellTimeActivation, scenario.lambda_, scenario.dwell_time)
    blend = builder.AddSystem(safedock.FunnelBlend, 9)
    sampled = builder.AddSystem(safedock.SampledPolicy, policy or safedock.ZeroPolicy(18, 9), 18,
                                scenario.policy_period, scenario.action_lower, scenario.action_upper)
    for name in ("y", "y_dot"):
        builder.Connect(plant.GetOutputPort(name), funnel.GetInputPort(name))
    builder.Connect(reference.GetOutputPort("y_ref"), funnel.GetInputPort("y_ref"))
    builder.Connect(reference.GetOutputPort("y_ref_dot"), funnel.GetInputPort("y_ref_dot"))
    builder.Connect(funnel.GetOutputPort("e2_norm"), activation.GetInputPort("e2_norm"))
    builder.Connect(activation.GetOutputPort("alpha"), blend.GetInputPort("alpha"))
    builder.Connect(funnel.GetOutputPort("u_funnel"), blend.GetInputPort("u_funnel"))
    builder.Connect(sampled.get_output_port(0), blend.GetInputPort("u_rl"))
    builder.Connect(blend.GetOutputPort("u"), plant.GetInputPort("u"))
    builder.Connect(plant.GetOutputPort("state"), sampled.get_input_port(0))
    builder.ExportOutput(plant.GetOutputPort("state"), "state")
    builder.ExportOutput(funnel.GetOutputPort("e1_norm"), "e1_norm")
    return builder.Build()


def simulate_docking_loop(scenario, policy=None):
    """Simulates build_docking_loop for the scenario's horizon from its initial state;
    returns (final plant state, largest |e1| seen at the policy's instants)."""
    diagram = build_docking_loop(scenario, policy)
    simulator = safedock.Simulator(diagram, integrator=scenario.integrator, max_step=0.05)
    context = simulator.get_mutable_context()
    plant = diagram.GetSubsystemByName("satellite")
    diagram.GetMutableSubsystemContext(plant, context).SetContinuousState(scenario.initial_state)
    simulator.Initialize()
    largest_e1 = 0.0
    steps = int(round(scenario.horizon / scenario.policy_period))
    for k in range(1, steps + 1):
        status = simulator.AdvanceTo(k * scenario.policy_period)
        if status["terminated"]:
            raise RuntimeError(status["text"])
        largest_e1 = max(largest_e1, diagram.get_output_port(1).Eval(simulator.get_context())[0])
    return diagram.get_output_port(0).Eval(simulator.get_context()), largest_e1


def main():
    """Runs both diagrams and prints what they did."""
    diagram = build_mass_spring_damper()
    simulator = safedock.Simulator(diagram, integrator="arkode-erk", rtol=1e-9, atol=1e-12)
    simulator.AdvanceTo(10.0)
    x = diagram.get_output_port(0).Eval(simulator.get_context())[0]
    print(f"mass-spring-damper: x(10) = {x:.9f}, closed form {mass_spring_damper_exact(10.0):.9f}")
    scenario = safedock.DockingScenario()
    state, largest_e1 = simulate_docking_loop(scenario)
    print(f"hand-built docking loop, zero policy: max |e1| = {largest_e1:.4f} at the policy instants, "
          f"final psi1 = {state[7]:.5f} rad")
    print(diagram.GetGraphvizString().splitlines()[0])
    assert np.isfinite(state).all()


if __name__ == "__main__":
    main()
