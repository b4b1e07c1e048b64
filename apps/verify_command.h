#pragma once
/// @file
/// `safedock verify`: the guarded loop under classes of stress, with a report.

#include <cstdint>
#include <string>

namespace safedock::apps {

/// Options of `safedock verify`.
struct VerifyOptions {
  std::string config;      ///< scenario YAML; empty: the seed's
  std::string filter;      ///< dwell_time_funnel | funnel | cbf | none | "" (the scenario's)
  std::string classes = "random,greedy,search,mismatch,saturation,noise";  ///< comma-separated; adversarial = greedy,search
  int episodes = 10000;    ///< per class
  int threads = 1;
  std::uint64_t seed = 0;
  std::string out_dir = "results/verify";
};

/// Runs the classes; writes DIR/summary.json, DIR/report.md, DIR/episodes.csv,
/// figures and DIR/worst/<class>_<rank>/ (replay folders). Returns 0; throws on bad input.
int RunVerify(const VerifyOptions& options);

}  // namespace safedock::apps
