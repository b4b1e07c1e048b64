#include "safedock/learning/nn/adam.h"

#include <cmath>
#include <cstdio>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "safedock/learning/nn/dense_kernels.h"
#include "safedock/learning/nn/text_io.h"

namespace safedock::nn {
namespace {

constexpr int kAdamFormatVersion = 1;

// `x` for a message ("nan", "-1", "3.5e+38").
std::string Text(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", x);
  return buffer;
}

void CheckOptions(const AdamOptions& o) {
  if (!(o.learning_rate >= 0.0)) throw std::invalid_argument("Adam: learning rate must be >= 0");
  if (!(o.beta1 >= 0.0 && o.beta1 < 1.0)) throw std::invalid_argument("Adam: beta1 must be in [0, 1)");
  if (!(o.beta2 >= 0.0 && o.beta2 < 1.0)) throw std::invalid_argument("Adam: beta2 must be in [0, 1)");
  if (!(o.epsilon >= 0.0)) throw std::invalid_argument("Adam: epsilon must be >= 0");
  if (std::isnan(o.max_grad_norm)) throw std::invalid_argument("Adam: max_grad_norm is NaN");
}

}  // namespace

template <typename T>
Adam<T>::Adam(int num_parameters, AdamOptions options) : options_(options) {
  if (num_parameters < 0) throw std::invalid_argument("Adam: negative parameter count");
  CheckOptions(options_);
  m_ = Vector::Zero(num_parameters);
  v_ = Vector::Zero(num_parameters);
  clipped_ = Vector::Zero(num_parameters);
}

template <typename T>
void Adam<T>::set_learning_rate(double lr) {
  AdamOptions o = options_;
  o.learning_rate = lr;
  CheckOptions(o);
  options_ = o;
}

template <typename T>
double Adam<T>::ClipByGlobalNorm(Eigen::Ref<Vector> g, double max_norm) {
  const double norm = g.template cast<double>().norm();
  if (max_norm > 0.0 && norm > max_norm) g *= static_cast<T>(max_norm / norm);
  return norm;
}

template <typename T>
double Adam<T>::Step(Eigen::Ref<Vector> params, const Eigen::Ref<const Vector>& grad) {
  if (params.size() != m_.size() || grad.size() != m_.size()) {
    throw std::invalid_argument("Adam::Step: expected " + std::to_string(m_.size()) + " parameters and gradients, got " +
                                std::to_string(params.size()) + " and " + std::to_string(grad.size()));
  }
  const T* g = grad.data();
  double norm = 0.0;
  if (options_.max_grad_norm > 0.0) {
    clipped_ = grad;
    norm = ClipByGlobalNorm(clipped_, options_.max_grad_norm);
    g = clipped_.data();
  } else {
    norm = static_cast<double>(grad.norm());  // in T: a diagnostic only
  }
  ++step_;
  const double t = static_cast<double>(step_);
  AdamCoefficients c;
  c.beta1 = options_.beta1;
  c.beta2 = options_.beta2;
  c.step_size = options_.learning_rate / (1.0 - std::pow(options_.beta1, t));
  c.sqrt_bias2 = std::sqrt(1.0 - std::pow(options_.beta2, t));
  c.epsilon = options_.epsilon;
  ActiveDenseKernels().For<T>().adam_step(static_cast<int>(m_.size()), params.data(), g, m_.data(), v_.data(), c);
  return norm;
}

template <typename T>
void Adam<T>::SetState(const Vector& m, const Vector& v, std::int64_t step) {
  if (m.size() != m_.size() || v.size() != v_.size()) {
    throw std::invalid_argument("Adam::SetState: moments have " + std::to_string(m.size()) + " and " +
                                std::to_string(v.size()) + " entries, expected " + std::to_string(m_.size()));
  }
  if (step < 0) throw std::invalid_argument("Adam::SetState: negative step count");
  if ((v.array() < T(0)).any()) throw std::invalid_argument("Adam::SetState: negative second moment");
  m_ = m;
  v_ = v;
  step_ = step;
}

template <typename T>
void Adam<T>::Write(std::ostream& os) const {
  os << "safedock-adam " << kAdamFormatVersion << "\n";
  const auto write = [&os](const char* key, double x) {
    os << key << ' ';
    detail::WriteExactDouble(os, x);
    os << '\n';
  };
  write("learning_rate", options_.learning_rate);
  write("beta1", options_.beta1);
  write("beta2", options_.beta2);
  write("epsilon", options_.epsilon);
  write("max_grad_norm", options_.max_grad_norm);
  os << "step " << step_ << "\n";
  os << "parameters " << m_.size() << "\n";
  os << "m\n";
  for (Eigen::Index i = 0; i < m_.size(); ++i) {
    detail::WriteExactDouble(os, static_cast<double>(m_[i]));
    os << '\n';
  }
  os << "v\n";
  for (Eigen::Index i = 0; i < v_.size(); ++i) {
    detail::WriteExactDouble(os, static_cast<double>(v_[i]));
    os << '\n';
  }
  os << "end\n";
  if (!os) throw std::runtime_error("Adam::Write: stream error");
}

template <typename T>
Adam<T> Adam<T>::Read(std::istream& is, std::int64_t expected_parameters) {
  detail::TokenReader in(is, "Adam");
  in.Expect("safedock-adam");
  const std::int64_t version = in.NextInteger("version");
  if (version != kAdamFormatVersion) {
    in.Fail("unsupported format version " + std::to_string(version) + " (this build reads " +
            std::to_string(kAdamFormatVersion) + ")");
  }
  AdamOptions o;
  in.Expect("learning_rate");
  o.learning_rate = in.NextDouble("learning_rate");
  in.Expect("beta1");
  o.beta1 = in.NextDouble("beta1");
  in.Expect("beta2");
  o.beta2 = in.NextDouble("beta2");
  in.Expect("epsilon");
  o.epsilon = in.NextDouble("epsilon");
  in.Expect("max_grad_norm");
  o.max_grad_norm = in.NextDouble("max_grad_norm");
  for (const double x : {o.learning_rate, o.beta1, o.beta2, o.epsilon, o.max_grad_norm}) {
    if (!std::isfinite(x)) in.Fail("an option is " + Text(x) + ", expected finite options");
  }
  in.Expect("step");
  const std::int64_t step = in.NextInteger("step");
  if (step < 0) in.Fail("step = " + std::to_string(step) + " is negative, expected >= 0");
  in.Expect("parameters");
  const std::int64_t n = in.NextInteger("parameter count");
  if (n < 0 || n > (std::int64_t{1} << 31) - 1) in.Fail("bad parameter count " + std::to_string(n));
  if (expected_parameters >= 0 && n != expected_parameters) {
    in.Fail("the moments have " + std::to_string(n) + " entries, expected " + std::to_string(expected_parameters) +
            " (the network's parameters)");
  }
  // Read as the stream backs them: a corrupt count (up to 2^31 - 1) allocates nothing
  // before the values are there (found by tests/fuzz).
  in.Expect("m");
  const Eigen::VectorXd m = in.NextDoubleVector("first moment", n);
  in.Expect("v");
  const Eigen::VectorXd v = in.NextDoubleVector("second moment", n);
  in.ExpectEnd();
  const Vector mt = m.cast<T>(), vt = v.cast<T>();
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string at = " " + std::to_string(i) + " of " + std::to_string(n) + " is ";
    if (!std::isfinite(mt[i])) in.Fail("first moment" + at + Text(m[i]) + ", expected a finite number");
    if (!std::isfinite(vt[i]) || !(vt[i] >= T(0))) {
      in.Fail("second moment" + at + Text(v[i]) + ", expected a finite number >= 0");
    }
  }
  try {
    Adam<T> adam(static_cast<int>(n), o);
    adam.SetState(mt, vt, step);
    return adam;
  } catch (const std::invalid_argument& e) {
    in.Fail(e.what());
  }
}

template class Adam<float>;
template class Adam<double>;

}  // namespace safedock::nn
