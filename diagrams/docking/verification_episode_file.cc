// A verification episode's replay folder: episode.yaml, scenario.yaml, actions.csv.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "safedock/common/atomic_file.h"
#include "safedock/common/csv.h"
#include "safedock/common/format.h"
#include "safedock/common/input_file.h"
#include "safedock/common/internal/yaml_reader.h"
#include "safedock/diagrams/docking/docking_verification.h"

namespace safedock {

namespace {

const char* PolicyName(VerificationPolicy p) {
  switch (p) {
    case VerificationPolicy::kRandom: return "random";
    case VerificationPolicy::kGreedy: return "greedy";
    case VerificationPolicy::kSequence: return "sequence";
  }
  return "?";
}

std::string ReadText(const std::string& path, const std::string& what) {
  RequireRegularFile(path, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot open " + what + " '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::invalid_argument("cannot read " + what + " '" + path + "'");
  return text.str();
}

std::vector<std::string> ActionHeader() {
  std::vector<std::string> header;
  for (int i = 1; i <= 9; ++i) header.push_back("a" + std::to_string(i));
  return header;
}

Eigen::MatrixXd ReadActions(const std::string& path) {
  RequireRegularFile(path, "actions file");
  const NumericCsv csv = ReadNumericCsv(path, ActionHeader());
  if (csv.rows.empty()) throw std::invalid_argument(path + ": no actions, expected one row per policy period");
  Eigen::MatrixXd actions(9, static_cast<Eigen::Index>(csv.rows.size()));
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    for (int i = 0; i < 9; ++i) actions(i, static_cast<Eigen::Index>(k)) = csv.rows[k][static_cast<std::size_t>(i)];
  }
  return actions;
}

void ReadExpected(internal::YamlMapReader r, DockingEpisodeResult* x) {
  x->violated = r.Required<bool>("violated");
  x->end_time = r.Required<double>("end_time");
  x->max_e1_norm = r.Required<double>("max_e1_norm");
  x->max_e2_norm = r.Required<double>("max_e2_norm");
  x->episode_return = r.Required<double>("episode_return");
  x->peak_correction = r.Required<double>("peak_correction");
  x->steps = r.Required<int>("steps");
  r.RefuseUnknownKeys();
}

}  // namespace

std::string VerificationEpisodeToYaml(const VerificationEpisode& e, const DockingEpisodeResult& x) {
  std::ostringstream out;
  out << "# safedock verify: one episode. Replay it with `safedock simulate --replay DIR`.\n"
      << "stress: " << StressClassName(e.stress) << "  # the class it came from\n"
      << "index: " << e.index << "  # in its class (kSearch: the search)\n"
      << "policy: " << PolicyName(e.policy) << "  # random | greedy | sequence (actions.csv)\n"
      << "seed: " << e.seed << "  # the policy's generator (the noise's: DockingNoiseSeed)\n"
      << "level: " << FormatYamlDouble(e.level) << "  # saturation: k; noise: sigma; else .nan\n"
      << "expected:  # what verify saw, to the last bit\n"
      << "  violated: " << (x.violated ? "true" : "false") << "\n"
      << "  end_time: " << FormatYamlDouble(x.end_time) << "\n"
      << "  max_e1_norm: " << FormatYamlDouble(x.max_e1_norm) << "\n"
      << "  max_e2_norm: " << FormatYamlDouble(x.max_e2_norm) << "\n"
      << "  episode_return: " << FormatYamlDouble(x.episode_return) << "\n"
      << "  peak_correction: " << FormatYamlDouble(x.peak_correction) << "\n"
      << "  steps: " << x.steps << "\n";
  return out.str();
}

void WriteVerificationEpisode(const std::string& dir, const VerificationEpisode& e, const DockingEpisodeResult& x) {
  std::filesystem::create_directories(dir);
  WriteFileAtomically(dir + "/scenario.yaml", DockingScenarioToYaml(e.scenario));
  if (e.policy == VerificationPolicy::kSequence) {
    std::string csv;
    for (const std::string& h : ActionHeader()) csv += (csv.empty() ? "" : ",") + h;
    csv += "\n";
    for (Eigen::Index k = 0; k < e.actions.cols(); ++k) {
      for (int i = 0; i < 9; ++i) csv += (i ? "," : "") + FormatDouble(e.actions(i, k));
      csv += "\n";
    }
    WriteFileAtomically(dir + "/actions.csv", csv);
  }
  WriteFileAtomically(dir + "/episode.yaml", VerificationEpisodeToYaml(e, x));
}

VerificationEpisode LoadVerificationEpisode(const std::string& dir, DockingEpisodeResult* expected) {
  if (!std::filesystem::is_directory(dir)) {
    throw std::invalid_argument("--replay '" + dir + "' is not a folder, expected one written by safedock verify "
                                "(episode.yaml, scenario.yaml)");
  }
  const std::string path = dir + "/episode.yaml";
  internal::YamlDocument document(path, "the replay episode");
  internal::YamlMapReader r = document.Root(ReadText(path, "replay episode"));
  VerificationEpisode e;
  e.stress = ParseStressClass(r.Get("stress", "a stress class").Scalar("a stress class"));
  e.index = r.Required<int>("index");
  e.policy = r.Get("policy", "random, greedy or sequence")
                 .Choice<VerificationPolicy>({{"random", VerificationPolicy::kRandom},
                                              {"greedy", VerificationPolicy::kGreedy},
                                              {"sequence", VerificationPolicy::kSequence}},
                                             "policy", "random, greedy or sequence");
  e.seed = r.Required<std::uint64_t>("seed");
  e.level = r.Required<double>("level");
  DockingEpisodeResult x;
  ReadExpected(r.Map("expected"), &x);
  r.RefuseUnknownKeys();
  e.scenario = LoadDockingScenario(dir + "/scenario.yaml");
  if (e.policy == VerificationPolicy::kSequence) e.actions = ReadActions(dir + "/actions.csv");
  if (expected != nullptr) *expected = x;
  return e;
}

std::string ReplayDifferences(const DockingEpisodeResult& x, const DockingEpisodeResult& r) {
  std::string d;
  auto check = [&d](const char* name, double expected, double got) {
    if (!(expected == got) && !(std::isnan(expected) && std::isnan(got))) {
      d += std::string("\n  ") + name + ": recorded " + FormatDouble(expected) + ", replayed " + FormatDouble(got);
    }
  };
  check("violated", x.violated, r.violated);
  check("end_time", x.end_time, r.end_time);
  check("max_e1_norm", x.max_e1_norm, r.max_e1_norm);
  check("max_e2_norm", x.max_e2_norm, r.max_e2_norm);
  check("episode_return", x.episode_return, r.episode_return);
  check("peak_correction", x.peak_correction, r.peak_correction);
  check("steps", static_cast<double>(x.steps), static_cast<double>(r.steps));
  return d;
}

}  // namespace safedock
