#include "verify_command.h"

#include <cmath>
#include <memory>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "cli.h"
#include "distributed_verification.h"
#include "docking_runs.h"
#include "verify_report.h"
#include "safedock/common/atomic_file.h"
#include "safedock/common/format.h"
#include "safedock/common/output_folder.h"
#include "safedock/common/thread_pool.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"
#include "safedock/diagrams/docking/docking_verification.h"

#include <nlohmann/json.hpp>

namespace safedock::apps {

namespace {

std::vector<StressClass> ParseClasses(const std::string& list) {
  std::vector<StressClass> classes;
  std::stringstream in(list);
  for (std::string name; std::getline(in, name, ',');) {
    if (name == "adversarial") {
      classes.push_back(StressClass::kGreedy);
      classes.push_back(StressClass::kSearch);
    } else {
      try {
        classes.push_back(ParseStressClass(name));
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--classes: ") + e.what());
      }
    }
  }
  if (classes.empty()) throw UsageError("--classes is empty, expected e.g. random,adversarial");
  return classes;
}

using Json = nlohmann::ordered_json;

std::string WorstName(const StressClassReport& report, std::size_t rank) {
  return std::string(StressClassName(report.stress)) + "_" + std::to_string(rank + 1);
}

Json LevelsJson(const StressClassSummary& s) {
  Json levels = Json::array();
  for (const auto& l : s.levels) {
    levels.push_back({{"level", l.level}, {"episodes", l.episodes}, {"violations", l.violations},
                      {"measured_exits", l.measured_exits}, {"max_e2_norm", l.max_e2}});
  }
  return levels;
}

Json WorstJson(const StressClassReport& report) {
  Json worst = Json::array();
  for (std::size_t k = 0; k < report.worst.size(); ++k) {
    const DockingEpisodeResult& r = report.worst_results[k];
    worst.push_back({{"replay", "worst/" + WorstName(report, k)},
                     {"seed", report.worst[k].seed},
                     {"level", report.worst[k].level},  // NaN (no level) is written as null
                     {"max_e1_norm", r.max_e1_norm},
                     {"max_e2_norm", r.max_e2_norm},
                     {"left_funnel", TrueErrorLeftFunnel(r) || MeasuredErrorLeftFunnel(r)},
                     {"message", r.violation_message}});
  }
  return worst;
}

Json ClassJson(const StressClassReport& report, const StressClassSummary& s) {
  return {{"class", StressClassName(report.stress)},
          {"episodes", s.episodes},
          {"violations", s.violations},
          {"measured_exits", s.measured_exits},
          {"verdict", s.verdict},
          {"max_e1_norm_quantiles", s.e1_quantiles},
          {"max_e2_norm_quantiles", s.e2_quantiles},
          {"min_margin", s.min_margin},
          {"min_margin_e1", s.min_margin_e1},
          {"peak_funnel_input", s.peak_correction},
          {"mean_interventions", s.mean_interventions},
          {"episodes_with_interventions", s.episodes_with_interventions},
          {"levels", LevelsJson(s)},
          {"worst", WorstJson(report)},
          {"search_progress", report.search_progress},
          {"wall_time_s", report.wall_time_s}};
}

std::string SummaryJson(const VerifyOptions& o, const DockingScenario& scenario,
                        const std::vector<StressClassReport>& reports, const std::vector<StressClassSummary>& sums) {
  Json classes = Json::array();
  for (std::size_t c = 0; c < reports.size(); ++c) classes.push_back(ClassJson(reports[c], sums[c]));
  const Json summary = {
      {"command", "verify"},
      {"filter", scenario.safety_filter.kind},
      {"config", o.config.empty() ? "(the paper's scenario)" : o.config},
      {"episodes_per_class", o.episodes},
      {"seed", o.seed},
      {"quantiles", "min, 50 %, 90 %, 99 %, max (nearest rank)"},
      {"note", "violations: the true error left the funnel (|e1| or |e2| reached 1); measured_exits: the filter's "
               "measured (noisy) error did, where the funnel law is undefined; min_margin = 1 - max |e2|"},
      {"classes", classes}};
  return summary.dump(2) + "\n";
}

// One row per episode: the data behind the figures.
std::string EpisodesCsv(const std::vector<StressClassReport>& reports) {
  std::string csv = "class,index,level,seed,max_e1_norm,max_e2_norm,violated,measured_exit,peak_funnel_input,"
                    "interventions,end_time\n";
  for (const StressClassReport& report : reports) {
    for (std::size_t k = 0; k < report.results.size(); ++k) {
      const DockingEpisodeResult& r = report.results[k];
      csv += std::string(StressClassName(report.stress)) + "," + std::to_string(k) + "," +
             (std::isnan(report.levels[k]) ? "" : FormatDouble(report.levels[k])) + "," + std::to_string(r.seed) +
             "," + FormatDouble(r.max_e1_norm) + "," + FormatDouble(r.max_e2_norm) + "," +
             (TrueErrorLeftFunnel(r) ? "1" : "0") + "," + (MeasuredErrorLeftFunnel(r) ? "1" : "0") + "," +
             FormatDouble(r.peak_correction) + "," + std::to_string(r.onsets.size()) + "," +
             FormatDouble(r.end_time) + "\n";
    }
  }
  return csv;
}

// Writes the results of `reports` into `out`, commits it and prints the verdicts (rank 0's part).
std::vector<StressClassSummary> WriteVerifyResults(const VerifyOptions& o, const DockingScenario& scenario,
                                                  const std::vector<StressClassReport>& reports, OutputFolder& out) {
  std::vector<StressClassSummary> sums;
  for (const StressClassReport& r : reports) sums.push_back(SummarizeStressClass(r));
  const std::string& dir = out.path();
  for (const StressClassReport& r : reports) {
    for (std::size_t k = 0; k < r.worst.size(); ++k) {
      WriteVerificationEpisode(dir + "/worst/" + WorstName(r, k), r.worst[k], r.worst_results[k]);
    }
  }
  WriteFileAtomically(dir + "/episodes.csv", EpisodesCsv(reports));
  WriteFileAtomically(dir + "/summary.json", SummaryJson(o, scenario, reports, sums));
  PlotVerification(dir, reports, sums);
  WriteFileAtomically(dir + "/report.md", VerifyReportMarkdown(o, scenario, reports, sums));
  for (std::size_t c = 0; c < reports.size(); ++c) {
    std::printf("  %-10s %6d episodes: %s\n", StressClassName(reports[c].stress), sums[c].episodes,
                sums[c].verdict.c_str());
  }
  out.Commit();
  std::printf("results in %s: report.md summary.json episodes.csv figures worst/\n", out.final_path().c_str());
  std::fflush(stdout);
  return sums;
}

// Whether the filter's contract (SafetyContract) covers the class: a filter that
// bounds |e1| promises it for exact measurements and unsaturated inputs (random,
// greedy, search), and under a model mismatch if its guarantee is model-free (the
// funnel's high-gain property); saturation and noise stress every filter of today
// beyond its assumptions (docs/verification.md).
bool ContractCovers(const SafetyContract& contract, StressClass stress) {
  if (!contract.guarded || !contract.bounds_e1) return false;
  if (stress == StressClass::kSaturation || stress == StressClass::kNoise) return false;
  return stress != StressClass::kMismatch || contract.model_free;
}

// 3 and a line on stderr per class the contract covers that the report marks as
// broken (a violation or a measured exit); 0 otherwise.
int VerifyExitCode(const DockingScenario& scenario, const std::vector<StressClassReport>& reports,
                   const std::vector<StressClassSummary>& sums) {
  int code = kExitSuccess;
  const SafetyContract contract = MakeSafetyLayer(scenario)->contract();
  for (std::size_t c = 0; c < reports.size(); ++c) {
    if (!ContractCovers(contract, reports[c].stress) || sums[c].violations + sums[c].measured_exits == 0) continue;
    code = NegativeResult(std::string("the guarantee is broken in class ") + StressClassName(reports[c].stress) +
                          ", which the filter's contract covers: " + sums[c].verdict);
  }
  return code;
}

// Runs the classes, each batch spread over the session's ranks; rank 0 prints.
std::vector<StressClassReport> RunClasses(const VerifyOptions& o, const VerificationOptions& options,
                                          const DockingScenario& scenario, const MpiSession& session) {
  const bool root = session.is_root();
  if (root) {
    const std::string ranks = session.size() > 1 ? " on each of " + std::to_string(session.size()) + " MPI ranks" : "";
    std::printf("verify: %d episode(s) per class, classes %s, safety filter %s, %d thread(s)%s, into %s\n",
                o.episodes, o.classes.c_str(),
                scenario.safety_filter.kind.c_str(), o.threads,
                ranks.c_str(), o.out_dir.c_str());
    std::fflush(stdout);
  }
  ThreadPool pool(o.threads);
  return RunVerification(
      scenario, options,
      [root](const std::string& line) {
        if (!root) return;
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
      },
      MakeDistributedBatchRunner(session, pool));
}

}  // namespace

int RunVerify(const VerifyOptions& o, const MpiSession& session) {
  VerificationOptions options;
  options.classes = ParseClasses(o.classes);
  options.episodes = o.episodes;
  options.threads = o.threads;
  options.seed = o.seed;
  AsUsageError([&] { ValidateVerificationOptions(options); });
  DockingScenario scenario = o.config.empty() ? DockingScenario() : LoadScenarioFile(o.config);
  ApplyGuardOptionsOf("", o.filter, &scenario);
  if (!session.is_root()) {  // the other ranks run their shares and write nothing
    RunClasses(o, options, scenario, session);
    return 0;
  }
  OutputFolder out = OutputFolder::Folder(o.out_dir);  // locked now; all results or none
  const std::vector<StressClassReport> reports = RunClasses(o, options, scenario, session);
  return VerifyExitCode(scenario, reports, WriteVerifyResults(o, scenario, reports, out));
}

void AddVerifyCommand(CommandRegistry& registry) {
  auto o = std::make_shared<VerifyOptions>();
  CLI::App* cmd = registry.app().add_subcommand(
      "verify", "Run the guarded loop under stress (random, adversaries, model mismatch, saturation, noise); write a report");
  ShowDefault(cmd->add_option("--config", o->config, "Scenario YAML"), "the paper's, see `safedock config`");
  ShowDefault(cmd->add_option("--filter", o->filter, FilterOptionHelp()), "the scenario's");
  cmd->add_option("--classes", o->classes,
                  "Comma-separated: random, greedy, search, mismatch, saturation, noise; adversarial = greedy,search")
      ->capture_default_str();
  cmd->add_option("--episodes", o->episodes, "Episodes per class")->capture_default_str();
  AddThreadsOption(cmd, &o->threads, "Episodes run in parallel");
  cmd->add_option("--seed", o->seed, "Every episode's seed derives from it")->capture_default_str()->check(kSeed);
  cmd->add_option("--out", o->out_dir, "Folder for the results")->capture_default_str()->check(kOutPath);
  registry.Add(cmd, [o](const MpiSession& session) { return RunVerify(*o, session); }, /*spreads_over_ranks=*/true);
}

}  // namespace safedock::apps
