#include "safedock/learning/rl/running_mean_std.h"

#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string>

#include "safedock/common/format.h"
#include "safedock/learning/nn/text_io.h"

namespace safedock::rl {

RunningMeanStd::RunningMeanStd(int size, double epsilon, double clip)
    : epsilon_(epsilon), clip_(clip), mean_(Eigen::VectorXd::Zero(size)), variance_(Eigen::VectorXd::Zero(size)) {
  if (size < 1) throw std::invalid_argument("RunningMeanStd: size must be >= 1");
  if (!(epsilon > 0.0) || !(clip > 0.0)) throw std::invalid_argument("RunningMeanStd: epsilon and clip must be > 0");
}

void RunningMeanStd::Update(const Eigen::Ref<const Eigen::MatrixXd>& samples) {
  if (samples.rows() != mean_.size() || samples.cols() < 1) {
    throw std::invalid_argument("RunningMeanStd::Update: got a " + std::to_string(samples.rows()) + " x " +
                                std::to_string(samples.cols()) + " batch, expected " + std::to_string(mean_.size()) +
                                " rows and at least one column");
  }
  const double n_b = static_cast<double>(samples.cols());
  const Eigen::VectorXd batch_mean = samples.rowwise().mean();
  const Eigen::VectorXd batch_var = (samples.colwise() - batch_mean).array().square().rowwise().mean();
  const double n_a = static_cast<double>(count_);
  const double n = n_a + n_b;
  const Eigen::VectorXd delta = batch_mean - mean_;
  mean_ += delta * (n_b / n);
  // M2 = M2_a + M2_b + delta^2 n_a n_b / n, variance = M2 / n.
  variance_ = (variance_ * n_a + batch_var * n_b + delta.array().square().matrix() * (n_a * n_b / n)) / n;
  count_ += samples.cols();
}

void RunningMeanStd::Normalize(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out) const {
  if (x.size() != mean_.size() || out.size() != mean_.size()) {
    throw std::invalid_argument("RunningMeanStd::Normalize: size " + std::to_string(x.size()) + ", expected " +
                                std::to_string(mean_.size()));
  }
  out = ((x - mean_).array() / (variance_.array() + epsilon_).sqrt()).cwiseMax(-clip_).cwiseMin(clip_).matrix();
}

void RunningMeanStd::Write(std::ostream& os) const {
  os << "safedock-running-mean-std 1\n" << mean_.size() << " " << count_ << "\n";
  nn::detail::WriteExactDouble(os, epsilon_);
  os << " ";
  nn::detail::WriteExactDouble(os, clip_);
  os << "\n";
  for (const Eigen::VectorXd* v : {&mean_, &variance_}) {
    for (Eigen::Index i = 0; i < v->size(); ++i) {
      nn::detail::WriteExactDouble(os, (*v)[i]);
      os << (i + 1 < v->size() ? " " : "\n");
    }
  }
  os << "end\n";
}

RunningMeanStd RunningMeanStd::Read(std::istream& is) {
  nn::detail::TokenReader in(is, "RunningMeanStd");
  in.Expect("safedock-running-mean-std");
  if (in.NextInteger("version") != 1) in.Fail("unsupported version");
  const std::int64_t size = in.NextInteger("size");
  if (size < 1 || size > 1000000) in.Fail("bad size");
  const std::int64_t count = in.NextInteger("count");
  if (count < 0) in.Fail("count = " + std::to_string(count) + " is negative, expected >= 0");
  const double epsilon = in.NextDouble("epsilon");
  const double clip = in.NextDouble("clip");
  for (const auto& [name, value] : {std::pair{"epsilon", epsilon}, std::pair{"clip", clip}}) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      in.Fail(std::string(name) + " = " + FormatForMessage(value) + ", expected 0 < " + name + " < inf");
    }
  }
  RunningMeanStd r(static_cast<int>(size), epsilon, clip);
  r.count_ = count;
  in.NextDoubles("mean", r.mean_);
  in.NextDoubles("variance", r.variance_);
  in.ExpectEnd();
  const std::string of = " of " + std::to_string(size) + " is ";
  for (Eigen::Index i = 0; i < r.mean_.size(); ++i) {
    if (!std::isfinite(r.mean_[i])) {
      in.Fail("mean " + std::to_string(i) + of + FormatForMessage(r.mean_[i]) + ", expected a finite number");
    }
    if (!(r.variance_[i] >= 0.0) || !std::isfinite(r.variance_[i])) {
      in.Fail("variance " + std::to_string(i) + of + FormatForMessage(r.variance_[i]) +
              ", expected a finite number >= 0");
    }
  }
  return r;
}

}  // namespace safedock::rl
