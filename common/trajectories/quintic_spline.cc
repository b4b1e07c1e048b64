#include "safedock/common/trajectories/quintic_spline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace safedock {

QuinticSpline::QuinticSpline(std::vector<double> knots, Eigen::MatrixXd values, Eigen::MatrixXd first_derivatives,
                             Eigen::MatrixXd second_derivatives)
    : knots_(std::move(knots)),
      values_(std::move(values)),
      first_derivatives_(std::move(first_derivatives)),
      second_derivatives_(std::move(second_derivatives)) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("QuinticSpline: " + what); };
  if (knots_.size() < 2) fail("knots: need at least 2, got " + std::to_string(knots_.size()));
  const Eigen::Index rows = static_cast<Eigen::Index>(knots_.size());
  if (values_.cols() < 1) fail("values: need at least one column");
  const auto check = [&](const Eigen::MatrixXd& m, const char* name) {
    if (m.rows() != rows || m.cols() != values_.cols()) {
      fail(std::string(name) + " is " + std::to_string(m.rows()) + " x " + std::to_string(m.cols()) + ", expected " +
           std::to_string(rows) + " x " + std::to_string(values_.cols()));
    }
    if (!m.allFinite()) fail(std::string(name) + " has a non-finite entry");
  };
  check(values_, "values");
  check(first_derivatives_, "first_derivatives");
  check(second_derivatives_, "second_derivatives");
  for (size_t k = 0; k < knots_.size(); ++k) {
    if (!std::isfinite(knots_[k])) fail("knot " + std::to_string(k) + " is not finite");
    if (k > 0 && !(knots_[k] > knots_[k - 1])) {
      fail("knots must increase strictly: knot " + std::to_string(k) + " = " + std::to_string(knots_[k]) +
           " after " + std::to_string(knots_[k - 1]));
    }
  }
}

void QuinticSpline::HermiteBasis(double s, double b[6], double db[6], double ddb[6]) {
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  b[0] = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5;
  b[1] = s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5;
  b[2] = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5;
  b[3] = 0.5 * s3 - s4 + 0.5 * s5;
  b[4] = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;
  b[5] = 10.0 * s3 - 15.0 * s4 + 6.0 * s5;
  db[0] = -30.0 * s2 + 60.0 * s3 - 30.0 * s4;
  db[1] = 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4;
  db[2] = s - 4.5 * s2 + 6.0 * s3 - 2.5 * s4;
  db[3] = 1.5 * s2 - 4.0 * s3 + 2.5 * s4;
  db[4] = -12.0 * s2 + 28.0 * s3 - 15.0 * s4;
  db[5] = 30.0 * s2 - 60.0 * s3 + 30.0 * s4;
  ddb[0] = -60.0 * s + 180.0 * s2 - 120.0 * s3;
  ddb[1] = -36.0 * s + 96.0 * s2 - 60.0 * s3;
  ddb[2] = 1.0 - 9.0 * s + 18.0 * s2 - 10.0 * s3;
  ddb[3] = 3.0 * s - 12.0 * s2 + 10.0 * s3;
  ddb[4] = -24.0 * s + 84.0 * s2 - 60.0 * s3;
  ddb[5] = 60.0 * s - 180.0 * s2 + 120.0 * s3;
}

int QuinticSpline::PieceIndex(double t) const {
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t);
  int k = static_cast<int>(it - knots_.begin()) - 1;
  return std::clamp(k, 0, static_cast<int>(knots_.size()) - 2);
}

double QuinticSpline::SecondDerivativeNormBound(int k) const {
  // On the piece, p''(s) h^2 = sum_i c_i ddb_i(s) is a cubic in s; the monomial
  // coefficients of ddb_i (see HermiteBasis), constant term first:
  static constexpr double kDdb[6][4] = {{0, -60, 180, -120}, {0, -36, 96, -60}, {1, -9, 18, -10},
                                        {0, 3, -12, 10},     {0, -24, 84, -60}, {0, 60, -180, 120}};
  const double h = knots_[k + 1] - knots_[k];
  double sum = 0.0;
  for (Eigen::Index j = 0; j < values_.cols(); ++j) {
    const double c[6] = {values_(k, j), h * first_derivatives_(k, j), h * h * second_derivatives_(k, j),
                         h * h * second_derivatives_(k + 1, j), h * first_derivatives_(k + 1, j), values_(k + 1, j)};
    double a[4] = {0, 0, 0, 0};
    for (int i = 0; i < 6; ++i) {
      for (int m = 0; m < 4; ++m) a[m] += c[i] * kDdb[i][m];
    }
    const auto cubic = [&](double x) { return ((a[3] * x + a[2]) * x + a[1]) * x + a[0]; };
    // The maximum of |cubic| on [0, 1] is at an end or at a root of a1 + 2 a2 x + 3 a3 x^2.
    double m = std::max(std::abs(cubic(0.0)), std::abs(cubic(1.0)));
    const double qa = 3.0 * a[3], qb = 2.0 * a[2], qc = a[1];
    if (qa != 0.0) {
      const double disc = qb * qb - 4.0 * qa * qc;
      if (disc >= 0.0) {
        for (double sign : {-1.0, 1.0}) {
          const double x = (-qb + sign * std::sqrt(disc)) / (2.0 * qa);
          if (x > 0.0 && x < 1.0) m = std::max(m, std::abs(cubic(x)));
        }
      }
    } else if (qb != 0.0) {
      const double x = -qc / qb;
      if (x > 0.0 && x < 1.0) m = std::max(m, std::abs(cubic(x)));
    }
    // A relative cushion for the rounding of the evaluation above.
    m = m * (1.0 + 1e-12) / (h * h);
    sum += m * m;
  }
  return std::sqrt(sum);
}

void QuinticSpline::Evaluate(double t, Eigen::Ref<Eigen::VectorXd> value, Eigen::Ref<Eigen::VectorXd> first_derivative,
                             Eigen::Ref<Eigen::VectorXd> second_derivative) const {
  const Eigen::Index n = values_.cols();
  if (value.size() != n || first_derivative.size() != n || second_derivative.size() != n) {
    throw std::invalid_argument("QuinticSpline::Evaluate: outputs have sizes " + std::to_string(value.size()) + ", " +
                                std::to_string(first_derivative.size()) + ", " +
                                std::to_string(second_derivative.size()) + ", expected " + std::to_string(n));
  }
  if (std::isnan(t)) throw std::invalid_argument("QuinticSpline::Evaluate: the time is NaN");
  if (t <= knots_.front() || t >= knots_.back()) {
    const Eigen::Index row = t <= knots_.front() ? 0 : values_.rows() - 1;
    value = values_.row(row).transpose();
    if (t == knots_.front() || t == knots_.back()) {
      first_derivative = first_derivatives_.row(row).transpose();
      second_derivative = second_derivatives_.row(row).transpose();
    } else {
      first_derivative.setZero();
      second_derivative.setZero();
    }
    return;
  }
  const int k = PieceIndex(t);
  const double h = knots_[k + 1] - knots_[k];
  const double s = (t - knots_[k]) / h;
  double b[6], db[6], ddb[6];
  HermiteBasis(s, b, db, ddb);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double c[6] = {values_(k, j), h * first_derivatives_(k, j), h * h * second_derivatives_(k, j),
                         h * h * second_derivatives_(k + 1, j), h * first_derivatives_(k + 1, j), values_(k + 1, j)};
    double v = 0.0, d = 0.0, dd = 0.0;
    for (int i = 0; i < 6; ++i) {
      v += b[i] * c[i];
      d += db[i] * c[i];
      dd += ddb[i] * c[i];
    }
    value[j] = v;
    first_derivative[j] = d / h;
    second_derivative[j] = dd / (h * h);
  }
}

}  // namespace safedock
