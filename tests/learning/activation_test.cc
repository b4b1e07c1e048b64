#include "safedock/learning/nn/activation.h"

#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>

namespace safedock::nn {
namespace {

Eigen::MatrixXd Sample() {
  Eigen::MatrixXd z(2, 3);
  z << -2.0, -0.3, 0.1, 0.7, 1.5, -1.1;
  return z;
}

TEST_CASE("Activations compute tanh, relu and identity element by element") {
  const Eigen::MatrixXd z = Sample();
  Eigen::MatrixXd a(2, 3);
  ActivationForward(Activation::kTanh, z, a);
  for (Eigen::Index i = 0; i < z.size(); ++i) CHECK(a(i) == std::tanh(z(i)));
  ActivationForward(Activation::kRelu, z, a);
  for (Eigen::Index i = 0; i < z.size(); ++i) CHECK(a(i) == std::max(0.0, z(i)));
  ActivationForward(Activation::kIdentity, z, a);
  CHECK(a == z);
  Eigen::MatrixXd in_place = z;
  ActivationForward(Activation::kTanh, in_place, in_place);
  for (Eigen::Index i = 0; i < z.size(); ++i) CHECK(in_place(i) == std::tanh(z(i)));
  Eigen::MatrixXd wrong(3, 2);
  CHECK_THROWS_AS(ActivationForward(Activation::kTanh, z, wrong), std::invalid_argument);
}

TEST_CASE("Activation backward from the forward output matches central differences") {
  const Eigen::MatrixXd z = Sample();  // no entry near the relu kink
  Eigen::MatrixXd da(2, 3);
  da << 0.3, -1.2, 2.0, 0.5, -0.7, 1.1;
  for (Activation act : {Activation::kTanh, Activation::kRelu, Activation::kIdentity}) {
    Eigen::MatrixXd a(2, 3), dz(2, 3);
    ActivationForward(act, z, a);
    ActivationBackward(act, a, da, dz);
    const double h = 1e-6;
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      Eigen::MatrixXd zp = z, zm = z, ap(2, 3), am(2, 3);
      zp(i) += h;
      zm(i) -= h;
      ActivationForward(act, zp, ap);
      ActivationForward(act, zm, am);
      const double fd = (ap(i) - am(i)) / (2 * h) * da(i);
      CHECK(dz(i) == Approx(fd).epsilon(1e-7).margin(1e-9));
    }
    Eigen::MatrixXd in_place = da;  // dz may alias da
    ActivationBackward(act, a, in_place, in_place);
    CHECK(in_place == dz);
  }
}

TEST_CASE("Activation names round trip and unknown names are refused") {
  for (Activation act : {Activation::kTanh, Activation::kRelu, Activation::kIdentity}) {
    CHECK(ActivationFromName(ActivationName(act)) == act);
  }
  CHECK_THROWS_WITH(ActivationFromName("sigmoid"), Catch::Contains("unknown activation 'sigmoid'"));
}

}  // namespace
}  // namespace safedock::nn
