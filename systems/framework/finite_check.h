#pragma once
/// @file
/// AllFinite: the framework's check that computed values are finite, cheap enough to
/// run on every cached value and derivative.

#include <Eigen/Core>

namespace safedock::internal {

/// Whether all `n` doubles at `v` are finite (neither infinite nor NaN): x - x is 0
/// for a finite x and NaN otherwise, and Eigen's vectorised sum keeps a NaN (about
/// a quarter of the instructions of allFinite(), which tests element by element).
inline bool AllFinite(const double* v, Eigen::Index n) {
  const Eigen::Map<const Eigen::ArrayXd> a(v, n);
  return (a - a).sum() == 0.0;
}

}  // namespace safedock::internal
