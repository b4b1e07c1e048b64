#pragma once
/// @file
/// VectorLogSink: records its input over time; VectorLog: the record.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// A time series of vectors of one size.
class VectorLog {
 public:
  /// An empty log of vectors of `size` elements.
  explicit VectorLog(int size = 0) : size_(size) {}
  /// Elements per sample.
  int size() const { return size_; }
  /// Number of samples.
  int num_samples() const { return static_cast<int>(times_.size()); }
  /// Time of sample `i`, seconds.
  double time(int i) const { return times_.at(i); }
  /// Value of sample `i`.
  Eigen::Map<const Eigen::VectorXd> value(int i) const {
    return Eigen::Map<const Eigen::VectorXd>(values_.data() + static_cast<size_t>(i) * size_, size_);
  }
  /// All times.
  const std::vector<double>& times() const { return times_; }
  /// Appends a sample.
  void Add(double t, const Eigen::Ref<const Eigen::VectorXd>& value);
  /// Reserves room for `samples` samples (so logging does not allocate).
  void Reserve(int samples);
  /// Removes all samples.
  void Clear();
  /// The log as CSV: a header "t,<names...>" then one row per sample (17 digits).
  /// `names` must have size() entries (default: x0, x1, ...).
  std::string ToCsv(const std::vector<std::string>& names = {}) const;
  /// Writes ToCsv(names) to `path` atomically.
  void WriteCsv(const std::string& path, const std::vector<std::string>& names = {}) const;

 private:
  int size_;
  std::vector<double> times_;
  std::vector<double> values_;
};

/// Records input "u" at initialisation and after every accepted step
/// (publish_period 0), or every `publish_period` seconds. The log lives in the
/// Context (one per context), read it with GetLog().
class VectorLogSink final : public LeafSystem {
 public:
  /// A sink for vectors of `size` elements.
  explicit VectorLogSink(int size, double publish_period = 0.0, std::string name = "");
  /// The log recorded in `context` (this sink's context).
  const VectorLog& GetLog(const Context& context) const;
  /// The log, writable (e.g. to Clear() or Reserve()).
  VectorLog& GetMutableLog(Context* context) const;

 private:
  int log_;
};

}  // namespace safedock
