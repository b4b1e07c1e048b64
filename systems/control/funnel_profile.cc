#include "safedock/systems/control/funnel_profile.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace safedock {

namespace {

[[noreturn]] void Reject(const std::string& what) {
  throw std::invalid_argument("FunnelProfile: " + what);
}

// The smootherstep S(s) = 10 s^3 - 15 s^4 + 6 s^5 and its first two derivatives.
double Step(double s) { return s * s * s * (10.0 + s * (-15.0 + 6.0 * s)); }
double StepSlope(double s) { return 30.0 * s * s * (1.0 - s) * (1.0 - s); }
double StepCurvature(double s) { return 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s); }

constexpr double kSmootherstepMaxCurvature = 5.773502691896257;  // 10 / sqrt(3) = max |S''|

}  // namespace

FunnelProfile::FunnelProfile(std::vector<double> times, std::vector<double> phis)
    : times_(std::move(times)), phis_(std::move(phis)) {
  if (times_.empty()) Reject("needs at least one knot");
  if (times_.size() != phis_.size()) {
    Reject(std::to_string(times_.size()) + " knot times but " + std::to_string(phis_.size()) +
           " values, expected as many of each");
  }
  for (size_t i = 0; i < times_.size(); ++i) {
    std::ostringstream at;
    at.precision(17);
    if (!std::isfinite(times_[i])) {
      at << "time[" << i << "] = " << times_[i] << " is not finite";
      Reject(at.str());
    }
    if (!(phis_[i] > 0.0) || !std::isfinite(phis_[i])) {
      at << "phi[" << i << "] = " << phis_[i] << " is invalid, expected 0 < phi < inf";
      Reject(at.str());
    }
    if (i > 0 && !(times_[i] > times_[i - 1])) {
      at << "time[" << i << "] = " << times_[i] << " does not exceed time[" << i - 1 << "] = " << times_[i - 1]
         << ", expected strictly increasing knot times";
      Reject(at.str());
    }
  }
}

int FunnelProfile::Locate(double t, double* s) const {
  const int n = static_cast<int>(times_.size()) - 1;
  *s = 0.0;
  if (!(t > times_.front())) return -1;  // also NaN: held at the first value
  if (t >= times_.back()) return n;
  const int i = static_cast<int>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
  *s = (t - times_[i]) / (times_[i + 1] - times_[i]);
  return i;
}

double FunnelProfile::phi(double t) const {
  double s = 0.0;
  const int i = Locate(t, &s);
  if (i < 0) return phis_.front();
  if (i >= static_cast<int>(times_.size()) - 1) return phis_.back();
  return phis_[i] + (phis_[i + 1] - phis_[i]) * Step(s);
}

double FunnelProfile::phi_dot(double t) const {
  double s = 0.0;
  const int i = Locate(t, &s);
  if (i < 0 || i >= static_cast<int>(times_.size()) - 1) return 0.0;
  return (phis_[i + 1] - phis_[i]) * StepSlope(s) / (times_[i + 1] - times_[i]);
}

double FunnelProfile::phi_ddot(double t) const {
  double s = 0.0;
  const int i = Locate(t, &s);
  if (i < 0 || i >= static_cast<int>(times_.size()) - 1) return 0.0;
  const double h = times_[i + 1] - times_[i];
  return (phis_[i + 1] - phis_[i]) * StepCurvature(s) / (h * h);
}

double FunnelProfile::min_phi() const { return *std::min_element(phis_.begin(), phis_.end()); }

double FunnelProfile::max_phi() const { return *std::max_element(phis_.begin(), phis_.end()); }

double FunnelProfile::max_phi_dot_bound() const {
  double b = 0.0;
  for (size_t i = 0; i + 1 < times_.size(); ++i) {
    b = std::max(b, kSmootherstepMaxSlope * std::abs(phis_[i + 1] - phis_[i]) / (times_[i + 1] - times_[i]));
  }
  return b;
}

double FunnelProfile::max_phi_ddot_bound() const {
  double b = 0.0;
  for (size_t i = 0; i + 1 < times_.size(); ++i) {
    const double h = times_[i + 1] - times_[i];
    b = std::max(b, kSmootherstepMaxCurvature * std::abs(phis_[i + 1] - phis_[i]) / (h * h));
  }
  return b;
}

double FunnelProfile::max_log_rate_bound() const {
  double b = 0.0;
  for (size_t i = 0; i + 1 < times_.size(); ++i) {
    const double low = std::min(phis_[i], phis_[i + 1]);
    b = std::max(b, kSmootherstepMaxSlope * std::abs(phis_[i + 1] - phis_[i]) / ((times_[i + 1] - times_[i]) * low));
  }
  return b;
}

double FunnelProfile::MaxRadius(double t0, double t1) const {
  if (t1 < t0) std::swap(t0, t1);
  double low = std::min(phi(t0), phi(t1));  // phi is monotone between knots
  for (size_t i = 0; i < times_.size(); ++i) {
    if (times_[i] > t0 && times_[i] < t1) low = std::min(low, phis_[i]);
  }
  return 1.0 / low;
}

std::vector<double> LimitFunnelLogRate(const std::vector<double>& times, std::vector<double> phis,
                                       double max_log_rate) {
  if (!(max_log_rate > 0.0) || !std::isfinite(max_log_rate)) {
    std::ostringstream msg;
    msg << "LimitFunnelLogRate: max_log_rate = " << max_log_rate << " is invalid, expected 0 < rate < inf [1/s]";
    throw std::invalid_argument(msg.str());
  }
  FunnelProfile check(times, phis);  // validates the knots
  const size_t n = times.size();
  auto ratio = [&](size_t i) { return 1.0 + max_log_rate * (times[i + 1] - times[i]) / kSmootherstepMaxSlope; };
  for (size_t i = n - 1; i-- > 0;) {  // backward: a tighter knot ahead raises the one before
    phis[i] = std::max(phis[i], phis[i + 1] / ratio(i));
  }
  for (size_t i = 0; i + 1 < n; ++i) {  // forward: a tighter knot behind raises the one after
    phis[i + 1] = std::max(phis[i + 1], phis[i] / ratio(i));
  }
  return phis;
}

}  // namespace safedock
