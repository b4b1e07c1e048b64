// A user's program built against an installed safedock with no compiler flags of
// its own. It checks, each against an independent closed form or loop:
// - a tiny diagram: x' = 2 from x(0) = 0 gives x(1) = 2;
// - the float networks on the library's fastest kernels (AVX2/AVX-512 chosen at run
//   time): an Mlp built, evaluated, differentiated, copied and destroyed here, so
//   that Eigen memory allocated inside the library is freed by this program (the
//   ABI hazard of an instruction-set-dependent build).
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <safedock/safedock.h>

namespace {

bool DiagramWorks() {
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
  return std::abs(value - 2.0) < 1e-9;
}

// y = W2 tanh(W1 x + b1) + b2 in double, by loops.
double ByHand(const safedock::nn::Mlp<float>& mlp, const Eigen::MatrixXf& x, int row, int col) {
  const auto& l0 = mlp.layer(0);
  const auto& l1 = mlp.layer(1);
  double y = l1.bias()[row];
  for (int h = 0; h < l0.out_dim(); ++h) {
    double z = l0.bias()[h];
    for (int i = 0; i < l0.in_dim(); ++i) z += double(l0.weight()(h, i)) * double(x(i, col));
    y += double(l1.weight()(row, h)) * std::tanh(z);
  }
  return y;
}

bool NetworkWorks() {
  std::mt19937_64 rng(7);
  std::vector<safedock::nn::Mlp<float>> nets;  // copies and frees cross the boundary
  nets.emplace_back(std::vector<int>{37, 256, 18}, safedock::nn::Activation::kTanh);
  nets[0].InitOrthogonal(rng, std::sqrt(2.0), 1.0);
  nets.push_back(nets[0]);
  Eigen::MatrixXf x = Eigen::MatrixXf::Random(37, 50);
  const Eigen::MatrixXf y = nets[1].Forward(x);
  double worst = 0.0;
  for (int j = 0; j < y.cols(); ++j) {
    for (int i = 0; i < y.rows(); ++i) worst = std::max(worst, std::abs(y(i, j) - ByHand(nets[0], x, i, j)));
  }
  nets[1].ZeroGrad();
  const Eigen::MatrixXf dx = nets[1].Backward(Eigen::MatrixXf::Ones(18, 50));
  Eigen::VectorXf grad;
  nets[1].GetGradients(&grad);
  nets.clear();
  std::printf("kernels %s: max |y - y_by_hand| = %.3g over %d entries; gradient norm %.6g\n",
              safedock::nn::ActiveDenseKernels().name, worst, int(y.size()), double(grad.norm()));
  // float32 through 37 + 256 terms of size <= ~1: a few 1e-6.
  return worst < 1e-4 && std::isfinite(grad.norm()) && grad.norm() > 0.0f && dx.allFinite();
}

}  // namespace

int main() { return DiagramWorks() && NetworkWorks() ? 0 : 1; }
