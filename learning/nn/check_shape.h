#pragma once
/// @file
/// CheckShape: the matrix-shape check shared by the learning code.

#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace safedock::nn {

/// Throws std::invalid_argument "<owner>: <what> is RxC, expected R'xC'" unless
/// rows x cols equals want_rows x want_cols.
inline void CheckShape(const char* owner, const char* what, Eigen::Index rows, Eigen::Index cols,
                       Eigen::Index want_rows, Eigen::Index want_cols) {
  if (rows != want_rows || cols != want_cols) {
    auto shape = [](Eigen::Index r, Eigen::Index c) { return std::to_string(r) + "x" + std::to_string(c); };
    throw std::invalid_argument(std::string(owner) + ": " + what + " is " + shape(rows, cols) + ", expected " +
                                shape(want_rows, want_cols));
  }
}

}  // namespace safedock::nn
