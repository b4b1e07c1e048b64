#pragma once
/// @file
/// CrossEntropySearch: maximises a black-box objective over a box by the cross-entropy method.

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace safedock {

/// Settings of the cross-entropy method.
struct CrossEntropyOptions {
  int population = 50;       ///< candidates per generation, >= 2
  int elites = 5;            ///< best candidates the next distribution is fitted to, 1..population
  int generations = 10;      ///< >= 1
  double smoothing = 0.7;    ///< weight of the elites' fit in the update, in (0, 1]
  double min_stddev = 0.02;  ///< floor of the standard deviation, as a fraction of the box width, >= 0
  std::uint64_t seed = 0;    ///< the sampler's seed
};

/// What a search found.
struct CrossEntropyResult {
  Eigen::VectorXd best;                 ///< the best candidate evaluated
  double best_value = 0.0;              ///< its objective
  std::vector<double> generation_best;  ///< the best objective of each generation
  long evaluations = 0;                 ///< objective evaluations (population x generations)
};

/// Maximises an objective over the box [lower, upper] (same size n >= 1, finite,
/// lower <= upper) with the cross-entropy method: each generation draws `population`
/// candidates from independent Gaussians N(mean_i, stddev_i^2), clipped to the box,
/// evaluates them all in one call of `evaluate` (which writes one value per column
/// of its n x population argument; it may run them in parallel), and moves mean and
/// stddev towards the mean and standard deviation of the `elites` best by `smoothing`.
/// The first mean is the box's centre, the first stddev half its width. Deterministic
/// for a seed (normals by Box-Muller on the top 53 bits of std::mt19937_64). Throws
/// std::invalid_argument for bad options or bounds, std::runtime_error for a NaN objective.
CrossEntropyResult CrossEntropySearch(
    const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const CrossEntropyOptions& options,
    const std::function<void(const Eigen::MatrixXd& candidates, Eigen::VectorXd* values)>& evaluate);

}  // namespace safedock
