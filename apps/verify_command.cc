#include "verify_command.h"

#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "cli.h"
#include "distributed_verification.h"
#include "docking_runs.h"
#include "safedock/common/output_folder.h"
#include "safedock/common/thread_pool.h"
#include "safedock/diagrams/docking/docking_verification.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"
#include "safedock/diagrams/docking/verification_report.h"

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

// Writes the results of `reports` into `out`, commits it and prints the verdicts (rank 0's part).
std::vector<StressClassSummary> WriteVerifyResults(const VerifyOptions& o, const DockingScenario& scenario,
                                                  const std::vector<StressClassReport>& reports, OutputFolder& out) {
  std::vector<StressClassSummary> sums;
  for (const StressClassReport& r : reports) sums.push_back(SummarizeStressClass(r));
  const VerificationRunSettings run{o.config, o.episodes, o.seed, o.threads, o.out_dir};
  WriteVerificationReport(out.path(), run, scenario, reports, sums);
  for (std::size_t c = 0; c < reports.size(); ++c) {
    std::printf("  %-10s %6d episodes: %s\n", StressClassName(reports[c].stress), sums[c].episodes,
                sums[c].verdict.c_str());
  }
  out.Commit();
  std::printf("results in %s: report.md summary.json episodes.csv figures worst/\n", out.final_path().c_str());
  std::fflush(stdout);
  return sums;
}

// 3 and a line on stderr per class the contract covers that the report marks as
// broken (a violation or a measured exit); 0 otherwise.
int VerifyExitCode(const DockingScenario& scenario, const std::vector<StressClassReport>& reports,
                   const std::vector<StressClassSummary>& sums) {
  int code = kExitSuccess;
  const SafetyContract contract = MakeSafetyLayer(scenario)->contract();
  for (std::size_t c = 0; c < reports.size(); ++c) {
    if (!ContractCoversStressClass(contract, reports[c].stress)) continue;
    if (sums[c].violations + sums[c].measured_exits == 0) continue;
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
