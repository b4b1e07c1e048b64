#include "safedock/systems/docking/paper_reference.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "safedock/common/trajectories/polynomial_piece.h"

namespace safedock {

namespace {

constexpr double kPi = std::numbers::pi;

// p1, p2, p3 of the header, coefficients in ascending powers of s = t - t0.
constexpr PolynomialPiece<3> kP1{0.0, {0.0, kPi / 40.0, kPi / 800.0, -kPi / 16000.0}};
constexpr PolynomialPiece<3> kP2{20.0, {0.0, 0.0, 3.0 * kPi / 400.0, -kPi / 4000.0}};
constexpr PolynomialPiece<3> kP3{40.0, {kPi / 2.0, 0.0, -kPi / 400.0, kPi / 16000.0}};

void CheckSize(const char* what, Eigen::Index size) {
  if (size != PaperReference::kSize) {
    throw std::invalid_argument(std::string("PaperReference::Evaluate: ") + what + " has size " +
                                std::to_string(size) + ", expected 9");
  }
}

}  // namespace

void PaperReference::Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value,
                              Eigen::Ref<Eigen::VectorXd> first_derivative,
                              Eigen::Ref<Eigen::VectorXd> second_derivative) const {
  CheckSize("value", value.size());
  CheckSize("first_derivative", first_derivative.size());
  CheckSize("second_derivative", second_derivative.size());
  if (std::isnan(t)) throw std::invalid_argument("PaperReference::Evaluate: the time is NaN");
  value.setZero();
  first_derivative.setZero();
  second_derivative.setZero();
  // Outside [0, 60]: hold the end value, with zero derivatives.
  const bool hold = t < start_time() || t > end_time();
  if (t < start_time()) t = start_time();
  if (t > end_time()) t = end_time();
  const PolynomialPiece<3>& piece = t <= 20.0 ? kP1 : (t <= 40.0 ? kP2 : kP3);
  const double v = piece.Value(t), d = piece.FirstDerivative(t), dd = piece.SecondDerivative(t);
  if (t <= 20.0) {
    value[7] = v;
    first_derivative[7] = d;
    second_derivative[7] = dd;
  } else if (t <= 40.0) {
    value[6] = v;
    value[7] = kPi / 2.0;
    value[8] = -v;
    first_derivative[6] = d;
    first_derivative[8] = -d;
    second_derivative[6] = dd;
    second_derivative[8] = -dd;
  } else {
    value[6] = kPi;
    value[7] = v;
    value[8] = -kPi;
    first_derivative[7] = d;
    second_derivative[7] = dd;
  }
  if (hold) {
    first_derivative.setZero();
    second_derivative.setZero();
  }
}

}  // namespace safedock
