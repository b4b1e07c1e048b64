#include "safedock/common/cross_entropy_search.h"

#include <cmath>
#include <stdexcept>

#include <catch2/catch.hpp>

namespace safedock {
namespace {

// Evaluates f on every column.
template <class F>
auto Columnwise(F f) {
  return [f](const Eigen::MatrixXd& x, Eigen::VectorXd* v) {
    for (Eigen::Index j = 0; j < x.cols(); ++j) (*v)[j] = f(x.col(j));
  };
}

TEST_CASE("CrossEntropySearch finds an interior maximum of a concave quadratic") {
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(6, -2.0), upper = Eigen::VectorXd::Constant(6, 3.0);
  Eigen::VectorXd centre(6);
  centre << 0.5, -1.0, 2.0, 0.0, 1.5, -0.25;
  CrossEntropyOptions o;
  o.population = 60;
  o.elites = 8;
  o.generations = 40;
  o.min_stddev = 0.0;
  const CrossEntropyResult r =
      CrossEntropySearch(lower, upper, o, Columnwise([&](const Eigen::VectorXd& x) { return -(x - centre).squaredNorm(); }));
  CHECK((r.best - centre).lpNorm<Eigen::Infinity>() < 1e-2);
  CHECK(r.best_value == Approx(-(r.best - centre).squaredNorm()));
  CHECK(r.evaluations == 60 * 40);
  REQUIRE(r.generation_best.size() == 40);
  CHECK(r.generation_best.back() > r.generation_best.front());
}

TEST_CASE("CrossEntropySearch finds a corner maximum of a linear objective and stays in the box") {
  const Eigen::VectorXd lower = Eigen::Vector3d(-1.0, 0.0, -5.0), upper = Eigen::Vector3d(1.0, 2.0, 5.0);
  const Eigen::Vector3d c(1.0, -2.0, 0.5);  // the maximiser is (1, 0, 5), value 1 + 0 + 2.5
  CrossEntropyOptions o;
  o.generations = 25;
  bool inside = true;
  const CrossEntropyResult r = CrossEntropySearch(lower, upper, o, [&](const Eigen::MatrixXd& x, Eigen::VectorXd* v) {
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      inside &= ((x.col(j) - lower).minCoeff() >= 0.0) && ((upper - x.col(j)).minCoeff() >= 0.0);
      (*v)[j] = c.dot(x.col(j));
    }
  });
  CHECK(inside);
  CHECK(r.best_value == Approx(3.5).margin(0.05));
}

TEST_CASE("CrossEntropySearch is deterministic for a seed, and bad settings are refused") {
  const Eigen::VectorXd lower = Eigen::VectorXd::Zero(4), upper = Eigen::VectorXd::Ones(4);
  auto f = Columnwise([](const Eigen::VectorXd& x) { return std::sin(7.0 * x.sum()); });
  CrossEntropyOptions o;
  o.seed = 9;
  CHECK(CrossEntropySearch(lower, upper, o, f).best == CrossEntropySearch(lower, upper, o, f).best);
  const std::vector<double> nine = CrossEntropySearch(lower, upper, o, f).generation_best;
  o.seed = 10;
  CHECK(CrossEntropySearch(lower, upper, o, f).generation_best != nine);
  CrossEntropyOptions bad;
  bad.elites = 0;
  CHECK_THROWS_AS(CrossEntropySearch(lower, upper, bad, f), std::invalid_argument);
  CHECK_THROWS_WITH(CrossEntropySearch(upper, lower, {}, f), Catch::Contains("expected finite lower <= upper"));
  auto nan = Columnwise([](const Eigen::VectorXd&) { return NAN; });
  CHECK_THROWS_WITH(CrossEntropySearch(lower, upper, {}, nan), Catch::Contains("NaN in generation 0"));
}

}  // namespace
}  // namespace safedock
