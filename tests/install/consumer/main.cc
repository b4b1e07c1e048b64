// Builds a tiny diagram through the umbrella header of an installed safedock and
// checks the result against the closed form: x' = 2 from x(0) = 0 gives x(1) = 2.
#include <cmath>
#include <cstdio>

#include <safedock/safedock.h>

int main() {
  safedock::DiagramBuilder builder("consumer");
  auto* two = builder.AddSystem<safedock::ConstantVectorSource>(Eigen::VectorXd::Constant(1, 2.0), "two");
  auto* x = builder.AddSystem<safedock::Integrator>(1, "x");
  builder.Connect(*two, *x);
  builder.ExportOutput(x->get_output_port(0), "x");
  auto diagram = builder.Build();
  safedock::Simulator simulator(*diagram);
  simulator.AdvanceTo(1.0);
  const double value = diagram->get_output_port(0).Eval(simulator.get_context())[0];
  std::printf("x(1) = %.12f\n", value);
  return std::abs(value - 2.0) < 1e-9 ? 0 : 1;
}
