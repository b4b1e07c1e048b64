#include "high_gain_command.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "cli.h"
#include "safedock/systems/satellite/high_gain_check.h"

namespace safedock::apps {

namespace {

void Print(const char* what, const HighGainMinimum& m) {
  std::printf("%-34s min eigenvalue %+.6e at phi=%+.4f theta=%+.4f psi=%+.4f theta1=%+.4f psi1=%+.4f theta2=%+.4f\n",
              what, m.min_eigenvalue, m.argmin[3], m.argmin[4], m.argmin[5], m.argmin[6], m.argmin[7], m.argmin[8]);
}

}  // namespace

int RunCheckHighGain(int points) {
  if (points < 2 || points > kMaxHighGainPointsPerAxis) {
    throw UsageError("--points " + std::to_string(points) + " is out of range, expected 2 <= --points <= " +
                     std::to_string(kMaxHighGainPointsPerAxis) + " (the grid has points^6 configurations)");
  }
  const SatelliteDynamics dynamics;
  const auto start = std::chrono::steady_clock::now();
  const HighGainCheckResult r = CheckHighGain(dynamics, points);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("high-gain check on %d points per axis (%lld configurations) in %.2f s:\n", points,
              static_cast<long long>(r.points), seconds);
  Print("sym(g^T M11) (the paper's check)", r.seed_check);
  Print("sym(M11^-1 g^T) (rows 1-6)", r.first_six_rows);
  Print("sym(B(q)) (full input matrix)", r.full_input_matrix);
  std::fflush(stdout);
  if (!r.AllPositiveDefinite()) return NegativeResult("the high-gain property fails: NOT positive definite on the grid");
  std::printf("positive definite everywhere on the grid\n");
  return kExitSuccess;
}

void AddCheckHighGainCommand(CommandRegistry& registry) {
  auto points = std::make_shared<int>(11);
  CLI::App* check = registry.app().add_subcommand("check-high-gain", "Check the high-gain property on the paper's grid");
  check->add_option("--points", *points, "Grid points per axis (>= 2)")->capture_default_str();
  registry.Add(check, [points](const MpiSession&) { return RunCheckHighGain(*points); });
}

}  // namespace safedock::apps
