#pragma once
/// @file
/// PolynomialPiece: one polynomial piece of a piecewise-polynomial trajectory.

#include <array>
#include <cstddef>

namespace safedock {

/// p(t) = sum_k c_k s^k with s = t - t0, for degree `Degree` >= 0, and its first two
/// derivatives, evaluated by Horner's rule. The coefficients are in the units of the
/// value per s^k. A literal type: pieces can be constexpr tables.
template <std::size_t Degree>
struct PolynomialPiece {
  double t0 = 0.0;                          ///< where s = 0 [s]
  std::array<double, Degree + 1> c{};       ///< c_0 ... c_Degree, ascending powers of s

  /// p(t).
  constexpr double Value(double t) const {
    const double s = t - t0;
    double v = 0.0;
    for (std::size_t k = Degree + 1; k-- > 0;) v = v * s + c[k];
    return v;
  }
  /// p'(t) [value units / s].
  constexpr double FirstDerivative(double t) const {
    const double s = t - t0;
    double v = 0.0;
    for (std::size_t k = Degree + 1; k-- > 1;) v = v * s + static_cast<double>(k) * c[k];
    return v;
  }
  /// p''(t) [value units / s^2].
  constexpr double SecondDerivative(double t) const {
    const double s = t - t0;
    double v = 0.0;
    for (std::size_t k = Degree + 1; k-- > 2;) v = v * s + static_cast<double>(k * (k - 1)) * c[k];
    return v;
  }
};

}  // namespace safedock
