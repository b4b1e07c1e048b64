#pragma once
// A 10-block diagram with continuous and discrete state: two mass-spring-dampers
// coupled through gains, an adder, a saturation, a zero-order hold and an integrator.
// Used by the threading and allocation tests and by the simulator benchmark.
#include <memory>

#include "safedock/diagrams/diagram_builder.h"
#include "safedock/systems/primitives/adder.h"
#include "safedock/systems/primitives/constant_vector_source.h"
#include "safedock/systems/primitives/gain.h"
#include "safedock/systems/primitives/integrator.h"
#include "safedock/systems/primitives/saturation.h"
#include "safedock/systems/primitives/zero_order_hold.h"
#include "tests/support/mass_spring_damper.h"

namespace safedock::test {

inline std::unique_ptr<Diagram> MakeControlledOscillators() {
  DiagramBuilder b("oscillators");
  auto* m1 = b.AddSystem<MassSpringDamper>(1.0, 4.0, 0.2);
  m1->set_name("m1");
  auto* m2 = b.AddSystem<MassSpringDamper>(2.0, 3.0, 0.1);
  m2->set_name("m2");
  auto* k12 = b.AddSystem<Gain>(-1.5, 1, "k12");
  auto* k21 = b.AddSystem<Gain>(0.7, 1, "k21");
  auto* bias = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Constant(1, 0.3), "bias");
  auto* sum = b.AddSystem<Adder>(2, 1, "sum");
  auto* sat = b.AddSystem<Saturation>(Eigen::VectorXd::Constant(1, -0.5), Eigen::VectorXd::Constant(1, 0.5), "sat");
  auto* zoh = b.AddSystem<ZeroOrderHold>(0.05, 1, 0.0, "zoh");
  auto* energy = b.AddSystem<Integrator>(1, "drift");
  auto* k_int = b.AddSystem<Gain>(-0.1, 1, "k_int");
  b.Connect(*m2, *k12);
  b.Connect(k12->get_output_port(0), sum->get_input_port(0));
  b.Connect(bias->get_output_port(0), sum->get_input_port(1));
  b.Connect(*sum, *sat);
  b.Connect(*sat, *m1);
  b.Connect(*m1, *zoh);
  b.Connect(*zoh, *k21);
  b.Connect(*k21, *energy);
  b.Connect(*energy, *k_int);
  b.Connect(*k_int, *m2);
  b.ExportOutput(m1->get_output_port(0), "x1");
  b.ExportOutput(m2->get_output_port(0), "x2");
  return b.Build();
}

}  // namespace safedock::test
