#pragma once
/// @file
/// SafetyFilter: the interface of a run-time safety filter, proposed input -> applied input.

#include <string>

#include <Eigen/Core>

namespace safedock {

/// What a safety filter sees at one instant. Units and frames are the plant's: its
/// state x, its output y (the tracked coordinates) and y_dot, the reference and its
/// first two derivatives, and the learner's proposed input u_rl.
struct SafetyFilterInput {
  double time;                          ///< t [s]
  const Eigen::VectorXd& state;         ///< x (state_size)
  const Eigen::VectorXd& y;             ///< y (output_size)
  const Eigen::VectorXd& y_dot;         ///< dy/dt (output_size)
  const Eigen::VectorXd& y_ref;         ///< y_ref(t) (output_size)
  const Eigen::VectorXd& y_ref_dot;     ///< dy_ref/dt (output_size)
  const Eigen::VectorXd& y_ref_ddot;    ///< d^2y_ref/dt^2 (output_size)
  const Eigen::VectorXd& u_rl;          ///< the proposed input (input_size)
};

/// A memoryless safety filter: given the plant's signals and the learner's proposed
/// input, the input to apply. Implement this to compare a new method in the docking
/// loop (SafetyFilterBlock makes it a block; MakeDockingDiagram takes one). Immutable
/// after construction: Filter() is const and may run on many threads at once; it
/// runs at every derivative evaluation, so it should not allocate. Filters that need
/// state or events (the paper's dwell-time funnel) are SafetyLayers instead, see
/// docs/control.md.
class SafetyFilter {
 public:
  virtual ~SafetyFilter() = default;

  /// A short name for reports and errors, e.g. "control_barrier_filter".
  virtual std::string name() const = 0;
  /// Size n of the plant state.
  virtual int state_size() const = 0;
  /// Size p of the plant output and of the reference.
  virtual int output_size() const = 0;
  /// Size m of the plant input (and of u_rl).
  virtual int input_size() const = 0;
  /// Writes the applied input `u` (input_size) for `input` and returns the filter's
  /// activity: 0 when it let u_rl through unchanged, > 0 (typically 1) when it acted.
  /// Throws (naming the filter) where it cannot compute a safe input.
  virtual double Filter(const SafetyFilterInput& input, Eigen::Ref<Eigen::VectorXd> u) const = 0;

 protected:
  SafetyFilter() = default;
  SafetyFilter(const SafetyFilter&) = default;
  SafetyFilter& operator=(const SafetyFilter&) = default;
};

/// The filter that does nothing: u = u_rl, activity 0 (a SafetyFilter that passes
/// through; the docking loop's unguarded layer is a cheaper pass-through block).
class NoSafetyFilter final : public SafetyFilter {
 public:
  /// For a plant with `state_size`, `output_size` and `input_size` (each >= 1).
  NoSafetyFilter(int state_size, int output_size, int input_size);
  /// "pass_through".
  std::string name() const override { return "pass_through"; }
  int state_size() const override { return n_; }
  int output_size() const override { return p_; }
  int input_size() const override { return m_; }
  /// u = u_rl; returns 0.
  double Filter(const SafetyFilterInput& input, Eigen::Ref<Eigen::VectorXd> u) const override;

 private:
  int n_, p_, m_;
};

}  // namespace safedock
