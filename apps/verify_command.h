#pragma once
/// @file
/// `safedock verify`: the guarded loop under classes of stress, with a report.

#include <cstdint>
#include <string>

#include "mpi_session.h"

namespace safedock::apps {

class CommandRegistry;

/// Options of `safedock verify`.
struct VerifyOptions {
  std::string config;      ///< scenario YAML; empty: the paper's
  std::string filter;      ///< a SafetyLayerRegistry name, or "" (the scenario's)
  std::string classes = "random,greedy,search,mismatch,saturation,noise";  ///< comma-separated; adversarial = greedy,search
  int episodes = 10000;    ///< per class
  int threads = 1;         ///< the command line's default: the cores available
  std::uint64_t seed = 0;
  std::string out_dir = "results/verify";
};

/// Runs the classes; writes DIR/summary.json, DIR/report.md, DIR/episodes.csv,
/// figures and DIR/worst/<class>_<rank>/ (replay folders). Returns 0, or 3 (a negative
/// result, said on stderr) if a class the filter's contract covers (random, greedy,
/// search, mismatch; with any filter but none) is broken; throws on bad input.
/// Over several ranks of `session`, every batch of episodes is spread over them
/// (MakeDistributedBatchRunner, each rank on options.threads threads); rank 0 alone
/// prints and writes, and the results equal one process's.
int RunVerify(const VerifyOptions& options, const MpiSession& session);

/// Adds `safedock verify` to `registry`.
void AddVerifyCommand(CommandRegistry& registry);

}  // namespace safedock::apps
