#pragma once
/// @file
/// TrackingError: the error of an output against its reference, and its rate.

#include <string>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Inputs "y", "y_dot", "y_ref", "y_ref_dot" (m each, in that order: the plant's
/// output, its time derivative, the reference and its derivative, in the output's
/// units and frame); outputs "e" = y - y_ref and "e_dot" = y_dot - y_ref_dot (m each).
/// "e" depends directly on y and y_ref only, "e_dot" on y_dot and y_ref_dot only, so
/// feeding e back into the source of y_dot is no algebraic loop. No state.
class TrackingError final : public LeafSystem {
 public:
  /// A tracking error of outputs of size `m` >= 1.
  explicit TrackingError(int m, std::string name = "tracking_error");

  /// Output size m.
  int size() const { return m_; }
  /// Input "y", the plant's output.
  const InputPort& get_y_input_port() const { return get_input_port(0); }
  /// Input "y_dot", the time derivative of y.
  const InputPort& get_y_dot_input_port() const { return get_input_port(1); }
  /// Input "y_ref", the reference for y.
  const InputPort& get_y_ref_input_port() const { return get_input_port(2); }
  /// Input "y_ref_dot", the time derivative of y_ref.
  const InputPort& get_y_ref_dot_input_port() const { return get_input_port(3); }
  /// Output "e" = y - y_ref.
  const OutputPort& get_e_output_port() const { return get_output_port(0); }
  /// Output "e_dot" = y_dot - y_ref_dot.
  const OutputPort& get_e_dot_output_port() const { return get_output_port(1); }

 private:
  int m_;
};

}  // namespace safedock
