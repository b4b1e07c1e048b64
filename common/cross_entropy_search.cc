#include "safedock/common/cross_entropy_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "safedock/common/format.h"
#include "safedock/common/random_numbers.h"

namespace safedock {

namespace {

void CheckArguments(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const CrossEntropyOptions& o) {
  if (lower.size() < 1 || lower.size() != upper.size()) {
    throw std::invalid_argument("CrossEntropySearch: bounds of sizes " + std::to_string(lower.size()) + " and " +
                                std::to_string(upper.size()) + ", expected equal sizes >= 1");
  }
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (!(std::isfinite(lower[i]) && std::isfinite(upper[i]) && lower[i] <= upper[i])) {
      throw std::invalid_argument("CrossEntropySearch: bounds [" + FormatDouble(lower[i]) + ", " +
                                  FormatDouble(upper[i]) + "] of element " + std::to_string(i) +
                                  ", expected finite lower <= upper");
    }
  }
  if (o.population < 2 || o.elites < 1 || o.elites > o.population || o.generations < 1 ||
      !(o.smoothing > 0.0 && o.smoothing <= 1.0) || !(o.min_stddev >= 0.0)) {
    throw std::invalid_argument("CrossEntropySearch: population " + std::to_string(o.population) + ", elites " +
                                std::to_string(o.elites) + ", generations " + std::to_string(o.generations) +
                                ", smoothing " + FormatDouble(o.smoothing) + ", min_stddev " +
                                FormatDouble(o.min_stddev) +
                                "; expected population >= 2, 1 <= elites <= population, generations >= 1, "
                                "0 < smoothing <= 1, min_stddev >= 0");
  }
}

// The indices of the `count` largest values, largest first (ties: lower index first).
std::vector<int> TopIndices(const Eigen::VectorXd& values, int count) {
  std::vector<int> order(static_cast<std::size_t>(values.size()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return values[a] > values[b]; });
  order.resize(static_cast<std::size_t>(count));
  return order;
}

}  // namespace

CrossEntropyResult CrossEntropySearch(
    const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const CrossEntropyOptions& options,
    const std::function<void(const Eigen::MatrixXd& candidates, Eigen::VectorXd* values)>& evaluate) {
  CheckArguments(lower, upper, options);
  const Eigen::Index n = lower.size();
  const Eigen::VectorXd width = upper - lower;
  Eigen::VectorXd mean = 0.5 * (lower + upper);
  Eigen::VectorXd stddev = 0.5 * width;
  std::mt19937_64 rng(options.seed);
  Eigen::MatrixXd candidates(n, options.population);
  Eigen::VectorXd values(options.population);
  CrossEntropyResult result;
  result.best_value = -std::numeric_limits<double>::infinity();
  for (int g = 0; g < options.generations; ++g) {
    for (Eigen::Index k = 0; k < candidates.size(); k += 2) {  // column-major: candidate by candidate
      const auto [z0, z1] = StandardNormalPair(rng);
      candidates(k) = std::clamp(mean[k % n] + stddev[k % n] * z0, lower[k % n], upper[k % n]);
      if (k + 1 < candidates.size()) {
        const Eigen::Index i = (k + 1) % n;
        candidates(k + 1) = std::clamp(mean[i] + stddev[i] * z1, lower[i], upper[i]);
      }
    }
    evaluate(candidates, &values);
    result.evaluations += options.population;
    if (values.hasNaN()) throw std::runtime_error("CrossEntropySearch: the objective is NaN in generation " +
                                                  std::to_string(g));
    const std::vector<int> elites = TopIndices(values, options.elites);
    result.generation_best.push_back(values[elites[0]]);
    if (values[elites[0]] > result.best_value) {
      result.best_value = values[elites[0]];
      result.best = candidates.col(elites[0]);
    }
    Eigen::VectorXd elite_mean = Eigen::VectorXd::Zero(n), elite_var = Eigen::VectorXd::Zero(n);
    for (int k : elites) elite_mean += candidates.col(k);
    elite_mean /= static_cast<double>(elites.size());
    for (int k : elites) elite_var += (candidates.col(k) - elite_mean).cwiseAbs2();
    elite_var /= static_cast<double>(elites.size());
    mean = options.smoothing * elite_mean + (1.0 - options.smoothing) * mean;
    stddev = (options.smoothing * elite_var.cwiseSqrt() + (1.0 - options.smoothing) * stddev)
                 .cwiseMax(options.min_stddev * width);
  }
  return result;
}

}  // namespace safedock
