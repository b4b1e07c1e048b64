#pragma once
/// @file
/// Element-wise activations (tanh, relu, identity) with their backward passes.

#include <cstddef>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "safedock/learning/nn/activation_kind.h"

namespace safedock::nn {

/// "identity", "tanh" or "relu" (the names used by the serialized formats).
inline std::string ActivationName(Activation act) {
  switch (act) {
    case Activation::kIdentity: return "identity";
    case Activation::kTanh: return "tanh";
    case Activation::kRelu: return "relu";
  }
  throw std::invalid_argument("ActivationName: unknown activation");
}

/// Inverse of ActivationName; throws std::invalid_argument for any other name.
inline Activation ActivationFromName(const std::string& name) {
  if (name == "identity") return Activation::kIdentity;
  if (name == "tanh") return Activation::kTanh;
  if (name == "relu") return Activation::kRelu;
  throw std::invalid_argument("unknown activation '" + name + "' (expected identity, tanh or relu)");
}

/// a = f(z), element by element. `a` must have the shape of `z`; it may be the same
/// matrix as `z` (in place). Allocates nothing.
inline void ActivationForward(Activation act, const Eigen::Ref<const Eigen::MatrixXd>& z,
                              Eigen::Ref<Eigen::MatrixXd> a) {
  if (a.rows() != z.rows() || a.cols() != z.cols()) {
    throw std::invalid_argument("ActivationForward: output shape differs from input shape");
  }
  switch (act) {
    case Activation::kIdentity: a = z; return;
    case Activation::kTanh: a = z.array().tanh().matrix(); return;
    case Activation::kRelu: a = z.array().max(0.0).matrix(); return;
  }
}

/// dz = f'(z) .* da, computed from the forward OUTPUT a = f(z) (not from z):
/// tanh: f' = 1 - a^2; relu: f' = 1 where a > 0, else 0 (the derivative at the kink
/// z = 0 is taken as 0); identity: f' = 1. `dz` may be the same matrix as `da`.
/// Allocates nothing.
inline void ActivationBackward(Activation act, const Eigen::Ref<const Eigen::MatrixXd>& a,
                               const Eigen::Ref<const Eigen::MatrixXd>& da, Eigen::Ref<Eigen::MatrixXd> dz) {
  if (a.rows() != da.rows() || a.cols() != da.cols() || dz.rows() != da.rows() || dz.cols() != da.cols()) {
    throw std::invalid_argument("ActivationBackward: shapes of a, da and dz differ");
  }
  switch (act) {
    case Activation::kIdentity: dz = da; return;
    case Activation::kTanh: dz = ((1.0 - a.array().square()) * da.array()).matrix(); return;
    case Activation::kRelu: dz = (a.array() > 0.0).select(da.array(), 0.0).matrix(); return;
  }
}

}  // namespace safedock::nn
