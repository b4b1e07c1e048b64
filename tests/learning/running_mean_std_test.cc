#include "safedock/learning/rl/running_mean_std.h"

#include <random>
#include <sstream>

#include <catch2/catch.hpp>

namespace safedock::rl {
namespace {

TEST_CASE("Batched running statistics equal the two-pass mean and variance of all samples") {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(3.0, 2.0);
  Eigen::MatrixXd all(3, 1000);
  for (Eigen::Index j = 0; j < all.cols(); ++j) all.col(j) << n(rng), 100.0 + 0.01 * n(rng), -n(rng);
  RunningMeanStd s(3);
  for (int start : {0, 1, 8, 300, 301}) {  // uneven batches: [0,1) [1,8) [8,300) [300,301) [301,1000)
    const int end = start == 0 ? 1 : start == 1 ? 8 : start == 8 ? 300 : start == 300 ? 301 : 1000;
    s.Update(all.middleCols(start, end - start));
  }
  const Eigen::VectorXd mean = all.rowwise().mean();
  const Eigen::VectorXd var = (all.colwise() - mean).array().square().rowwise().mean();
  CHECK(s.count() == 1000);
  CHECK((s.mean() - mean).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(((s.variance() - var).array() / var.array()).abs().maxCoeff() < 1e-10);
  Eigen::VectorXd out(3);
  s.Normalize(all.col(0), out);
  CHECK(out[0] == Approx((all(0, 0) - mean[0]) / std::sqrt(var[0] + 1e-8)).epsilon(1e-9));
  s.Normalize(Eigen::Vector3d(1e9, 0, 0), out);
  CHECK(out[0] == 10.0);  // clipped
}

TEST_CASE("RunningMeanStd round-trips exactly and refuses a truncated stream") {
  RunningMeanStd s(2, 1e-6, 5.0);
  s.Update((Eigen::MatrixXd(2, 3) << 1, 2, 4, -1, 0.5, 1.0 / 3.0).finished());
  std::stringstream buffer;
  s.Write(buffer);
  const std::string text = buffer.str();
  std::istringstream in(text);
  const RunningMeanStd t = RunningMeanStd::Read(in);
  CHECK(t.count() == 3);
  CHECK(t.mean() == s.mean());
  CHECK(t.variance() == s.variance());
  std::istringstream cut(text.substr(0, text.size() / 2));
  CHECK_THROWS_WITH(RunningMeanStd::Read(cut), Catch::Contains("truncated"));
}

}  // namespace
}  // namespace safedock::rl
