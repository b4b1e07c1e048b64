// Plan + smooth + certify a reference for the built-in docking scene (issue 6), with
// each stage's wall time as counters; the cost of one clearance query; and the
// docking loop's clearance minima, by all pairs and by branch and bound.
// Run: build/bench/planning_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "safedock/planning/reference_planner.h"

namespace safedock {
namespace {

// Runs the pipeline once per iteration (seeds 1, 2, ...) with `options`, reporting
// each stage's mean wall time (certify_ms includes the funnel shaping).
void RunPipeline(benchmark::State& state, ReferencePlanOptions options) {
  const CollisionWorld world(DefaultDockingScene());
  double plan = 0, smooth = 0, certify = 0, iterations = 0, certified = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    options.planner.seed = seed++;
    const ReferencePlan r = PlanReference(world, options);
    plan += r.plan_time;
    smooth += r.smooth_time;
    certify += r.certify_time;
    iterations += r.smoothing.iterations;
    certified += r.certificate.certified ? 1.0 : 0.0;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["plan_ms"] = 1e3 * plan / n;
  state.counters["smooth_ms"] = 1e3 * smooth / n;
  state.counters["certify_ms"] = 1e3 * certify / n;
  state.counters["total_ms"] = 1e3 * (plan + smooth + certify) / n;
  state.counters["ipopt_iter"] = iterations / n;
  state.counters["certified"] = certified / n;
}

// RRTConnect, 30 s, phi = 30, the global Lipschitz bound (the certificate before issue 16).
void BM_PlanSmoothCertify(benchmark::State& state) {
  ReferencePlanOptions options;
  options.bound = TubeBound::kGlobal;
  RunPipeline(state, options);
}
BENCHMARK(BM_PlanSmoothCertify)->Unit(benchmark::kMillisecond)->Iterations(10);

// The same with the local (Jacobian) bound.
void BM_PlanSmoothCertifyLocal(benchmark::State& state) { RunPipeline(state, ReferencePlanOptions{}); }
BENCHMARK(BM_PlanSmoothCertifyLocal)->Unit(benchmark::kMillisecond)->Iterations(10);

// Plan, smooth, shape the funnel from the clearance and certify it (safedock plan --shape-funnel).
void BM_PlanSmoothShapeCertify(benchmark::State& state) {
  ReferencePlanOptions options;
  options.shaping = FunnelShapingOptions{};
  RunPipeline(state, options);
}
BENCHMARK(BM_PlanSmoothShapeCertify)->Unit(benchmark::kMillisecond)->Iterations(10);

void BM_ClearanceQuery(benchmark::State& state) {
  const CollisionWorld world(DefaultDockingScene());
  Eigen::VectorXd d;
  Eigen::Vector3d q(0.5, 0.5, -0.7);
  for (auto _ : state) {
    world.Distances(q, &d);
    benchmark::DoNotOptimize(d.data());
    q[0] += 1e-9;
  }
  state.counters["pairs"] = static_cast<double>(d.size());
}
BENCHMARK(BM_ClearanceQuery);

// 64 configurations from the start (q = 0) to the built-in goal, the body still: the
// docking loop's clearance queries along an approach, near the target at the end.
std::vector<Vector9d> Approach() {
  std::vector<Vector9d> qs;
  for (int k = 0; k < 64; ++k) {
    Vector9d q = Vector9d::Zero();
    q.tail<3>() = (k / 63.0) * Eigen::Vector3d(1.0750, 0.9630, -1.4643);
    qs.push_back(q);
  }
  return qs;
}

// The loop's clearance (smallest target distance, smallest over all pairs) by every
// pair's FCL distance, then the minima: the brute force SmallestDistances replaces.
void BM_SceneMinimaAllPairs(benchmark::State& state) {
  const CollisionWorld world(DefaultDockingScene());
  const std::vector<Vector9d> qs = Approach();
  Eigen::VectorXd d;
  std::size_t k = 0;
  for (auto _ : state) {
    world.Distances(qs[k++ % qs.size()], &d);
    double to_obstacles = INFINITY;
    for (std::size_t p = 0; p < world.pairs().size(); ++p) {
      if (world.pairs()[p].obstacle >= 0) to_obstacles = std::min(to_obstacles, d[static_cast<Eigen::Index>(p)]);
    }
    benchmark::DoNotOptimize(to_obstacles);
    benchmark::DoNotOptimize(d.minCoeff());
  }
}
BENCHMARK(BM_SceneMinimaAllPairs);

// The same minima by CollisionWorld::SmallestDistances (branch and bound over the pairs).
void BM_SceneMinimaBranchAndBound(benchmark::State& state) {
  const CollisionWorld world(DefaultDockingScene());
  const std::vector<Vector9d> qs = Approach();
  std::size_t k = 0;
  for (auto _ : state) {
    double to_obstacles = INFINITY, smallest = INFINITY;
    world.SmallestDistances(qs[k++ % qs.size()], &to_obstacles, &smallest);
    benchmark::DoNotOptimize(to_obstacles);
    benchmark::DoNotOptimize(smallest);
  }
}
BENCHMARK(BM_SceneMinimaBranchAndBound);

}  // namespace
}  // namespace safedock
