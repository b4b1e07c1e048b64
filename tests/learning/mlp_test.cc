#include "safedock/learning/nn/mlp.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

namespace safedock::nn {
namespace {

double RelativeError(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-4});
}

Eigen::MatrixXd RandomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = 2.0 * UniformUnit(rng) - 1.0;
  return m;
}

/// The smallest |pre-activation| of the hidden layers, recomputed layer by layer
/// with Dense<double>::Forward (independently of Mlp<double>'s workspace).
double SmallestHiddenPreActivation(const Mlp<double>& mlp, const Eigen::MatrixXd& x) {
  double smallest = INFINITY;
  Eigen::MatrixXd a = x;
  for (int l = 0; l + 1 < mlp.num_layers(); ++l) {
    Eigen::MatrixXd z(mlp.layer(l).out_dim(), x.cols());
    mlp.layer(l).Forward(a, z);
    smallest = std::min(smallest, z.cwiseAbs().minCoeff());
    a = z.array().max(0.0).matrix();
  }
  return smallest;
}

TEST_CASE("Mlp backward matches central differences of sum(c .* Y) for every parameter and input") {
  for (Activation act : {Activation::kTanh, Activation::kRelu}) {
    CAPTURE(ActivationName(act));
    std::mt19937_64 rng(2024);
    Mlp<double> mlp({3, 5, 4, 2}, act);
    mlp.InitXavierUniform(rng);
    for (int l = 0; l < mlp.num_layers(); ++l) mlp.layer(l).bias() = 0.3 * RandomMatrix(mlp.layer(l).out_dim(), 1, rng);
    const Eigen::MatrixXd x = RandomMatrix(3, 6, rng);
    const Eigen::MatrixXd c = RandomMatrix(2, 6, rng);
    if (act == Activation::kRelu) REQUIRE(SmallestHiddenPreActivation(mlp, x) > 1e-4);

    mlp.ZeroGrad();
    mlp.Forward(x);
    const Eigen::MatrixXd dx = mlp.Backward(c);
    Eigen::VectorXd grad, theta;
    mlp.GetGradients(&grad);
    mlp.GetParameters(&theta);
    REQUIRE(grad.size() == mlp.num_parameters());
    REQUIRE(mlp.num_parameters() == (3 * 5 + 5) + (5 * 4 + 4) + (4 * 2 + 2));

    Mlp<double> probe = mlp;
    const auto loss = [&](const Eigen::VectorXd& params, const Eigen::MatrixXd& input) {
      probe.SetParameters(params);
      return (c.array() * probe.Forward(input).array()).sum();
    };
    const double h = 1e-5;
    double worst = 0.0;
    for (Eigen::Index i = 0; i < theta.size(); ++i) {
      Eigen::VectorXd p = theta, m = theta;
      p[i] += h;
      m[i] -= h;
      worst = std::max(worst, RelativeError(grad[i], (loss(p, x) - loss(m, x)) / (2 * h)));
    }
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      Eigen::MatrixXd xp = x, xm = x;
      xp(i) += h;
      xm(i) -= h;
      worst = std::max(worst, RelativeError(dx(i), (loss(theta, xp) - loss(theta, xm)) / (2 * h)));
    }
    CHECK(worst < 1e-6);

    // A second Forward/Backward pair adds the same gradient; ZeroGrad clears it.
    mlp.Forward(x);
    mlp.Backward(c);
    Eigen::VectorXd twice;
    mlp.GetGradients(&twice);
    CHECK(twice.isApprox(2 * grad, 1e-14));
    mlp.ZeroGrad();
    mlp.GetGradients(&twice);
    CHECK(twice.isZero(0.0));
  }
}

TEST_CASE("Mlp forward equals the composition of its layers") {
  std::mt19937_64 rng(9);
  Mlp<double> mlp({2, 8, 3}, Activation::kTanh);
  mlp.InitOrthogonal(rng, std::sqrt(2.0), 0.01);
  const Eigen::MatrixXd x = RandomMatrix(2, 4, rng);
  const Eigen::MatrixXd expected =
      (mlp.layer(1).weight() * (mlp.layer(0).weight() * x).array().tanh().matrix()).colwise() + mlp.layer(1).bias();
  CHECK(mlp.Forward(x).isApprox(expected, 1e-14));
  // The output layer got the output gain: its rows are orthogonal with norm 0.01.
  const Eigen::MatrixXd gram = mlp.layer(1).weight() * mlp.layer(1).weight().transpose();
  CHECK((gram - 1e-4 * Eigen::MatrixXd::Identity(3, 3)).cwiseAbs().maxCoeff() < 1e-15);
  // A batch of another size works too.
  CHECK(mlp.Forward(x.leftCols(1)).isApprox(expected.leftCols(1), 1e-14));
}

TEST_CASE("Mlp checks its sizes and the call order") {
  CHECK_THROWS_AS(Mlp<double>({4}, Activation::kTanh), std::invalid_argument);
  CHECK_THROWS_AS(Mlp<double>({4, 0, 2}, Activation::kTanh), std::invalid_argument);
  // Sizes whose product overflows int (2^24 x 2^24) are refused before anything is allocated.
  CHECK_THROWS_WITH(Mlp<float>({37, 1 << 24, 1 << 24, 18}, Activation::kTanh),
                    "Mlp: the sizes give more than 268435456 parameters (637534208 in the first 1 layer(s))");
  Mlp<double> mlp({3, 4, 2}, Activation::kRelu);
  CHECK_THROWS_AS(mlp.Backward(Eigen::MatrixXd::Zero(2, 1)), std::logic_error);
  CHECK_THROWS_AS(mlp.Forward(Eigen::MatrixXd::Zero(2, 1)), std::invalid_argument);
  mlp.Forward(Eigen::MatrixXd::Zero(3, 5));
  CHECK_THROWS_AS(mlp.Backward(Eigen::MatrixXd::Zero(2, 4)), std::invalid_argument);
  CHECK_THROWS_AS(mlp.SetParameters(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST_CASE("Mlp initialization is deterministic in the seed") {
  const auto params = [](std::uint64_t seed, bool orthogonal) {
    std::mt19937_64 rng(seed);
    Mlp<double> mlp({4, 16, 16, 2}, Activation::kTanh);
    if (orthogonal) {
      mlp.InitOrthogonal(rng, std::sqrt(2.0), 1.0);
    } else {
      mlp.InitXavierUniform(rng);
    }
    Eigen::VectorXd theta;
    mlp.GetParameters(&theta);
    return theta;
  };
  for (bool orthogonal : {true, false}) {
    CHECK(params(1, orthogonal) == params(1, orthogonal));
    CHECK(params(1, orthogonal) != params(2, orthogonal));
  }
}

TEST_CASE("Mlp flat parameters round trip in layer order (W column-major, then b)") {
  Mlp<double> mlp({2, 3, 1}, Activation::kTanh);
  Eigen::VectorXd theta = Eigen::VectorXd::LinSpaced(mlp.num_parameters(), 1, mlp.num_parameters());
  mlp.SetParameters(theta);
  CHECK(mlp.layer(0).weight()(1, 0) == 2);  // column-major
  CHECK(mlp.layer(0).weight()(0, 1) == 4);
  CHECK(mlp.layer(0).bias()(0) == 7);
  CHECK(mlp.layer(1).weight()(0, 2) == 12);
  CHECK(mlp.layer(1).bias()(0) == 13);
  Eigen::VectorXd back;
  mlp.GetParameters(&back);
  CHECK(back == theta);
  mlp.SetGradients(2 * theta);
  mlp.GetGradients(&back);
  CHECK(back == 2 * theta);
}

TEST_CASE("Mlp serialization round trips bitwise and refuses truncated streams") {
  std::mt19937_64 rng(77);
  Mlp<double> mlp({5, 7, 3}, Activation::kRelu);
  mlp.InitOrthogonal(rng, std::sqrt(2.0), 0.01);
  mlp.layer(0).bias()(2) = 1.0 / 3.0;
  mlp.layer(1).bias()(0) = -0x1.fffffffffffffp-1022;  // an extreme exponent
  std::stringstream ss;
  mlp.Write(ss);
  const std::string text = ss.str();
  const Mlp<double> back = Mlp<double>::Read(ss);
  CHECK(back.sizes() == mlp.sizes());
  CHECK(back.hidden_activation() == Activation::kRelu);
  Eigen::VectorXd a, b;
  mlp.GetParameters(&a);
  back.GetParameters(&b);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0);

  for (std::size_t cut : {std::size_t{0}, std::size_t{10}, text.size() / 2, text.size() - 3, text.size() - 2}) {
    CAPTURE(cut);
    std::istringstream truncated(text.substr(0, cut));
    CHECK_THROWS_WITH(Mlp<double>::Read(truncated), Catch::Contains("Mlp::Read: truncated"));
  }
  std::string wrong_version = text;
  wrong_version.replace(wrong_version.find(" 1\n"), 3, " 9\n");
  std::istringstream wv(wrong_version);
  CHECK_THROWS_WITH(Mlp<double>::Read(wv), Catch::Contains("unsupported format version 9"));
  std::istringstream huge("safedock-mlp 1\nactivation tanh\nsizes 3 16777216 16777216 18\nparameters 0\nend\n");
  CHECK_THROWS_WITH(Mlp<double>::Read(huge), Catch::StartsWith("Mlp::Read: the sizes give 281475295477778 parameters, more than an Mlp holds (268435456)"));
  std::istringstream garbage("hello world\n");
  CHECK_THROWS_WITH(Mlp<double>::Read(garbage), Catch::Contains("expected 'safedock-mlp'"));
}

// Found by tests/fuzz: sizes that pass the per-layer bound (<= 2^24) were allocated
// before their parameter count was checked (here 2^51 bytes: std::bad_alloc), and their
// count overflowed an int.
TEST_CASE("Mlp::Read checks the parameter count of the sizes before allocating the layers") {
  std::istringstream huge("safedock-mlp 1\nactivation tanh\nsizes 3 16777216 16777216 18\nparameters 5\n0x1p+0\nend\n");
  CHECK_THROWS_WITH(Mlp<double>::Read(huge), Catch::Contains("Mlp::Read: the sizes give 281475295477778 parameters, "
                                                             "more than an Mlp holds (268435456)"));
  std::istringstream overflow("safedock-mlp 1\nactivation relu\nsizes 2 65536 65536\nparameters 7\nend\n");
  CHECK_THROWS_WITH(Mlp<float>::Read(overflow), Catch::Contains("the sizes give 4295032832 parameters"));
  std::istringstream mismatch("safedock-mlp 1\nactivation relu\nsizes 2 4 3\nparameters 7\nend\n");
  CHECK_THROWS_WITH(Mlp<float>::Read(mismatch), Catch::Contains("parameter count 7 does not match the sizes (15)"));
}

}  // namespace
}  // namespace safedock::nn
