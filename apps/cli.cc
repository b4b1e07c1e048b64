#include "cli.h"

#include <iostream>

#include "safedock/common/available_cores.h"
#include "safedock/diagrams/simulator_config.h"

namespace safedock::apps {

int NegativeResult(const std::string& message) {
  std::cerr << "safedock: " << message << "\n";
  return kExitNegative;
}

void Warn(const std::string& message) { std::cerr << "safedock: warning: " << message << "\n" << std::flush; }

void CommandRegistry::Add(CLI::App* cli, std::function<int(const MpiSession&)> run, bool spreads_over_ranks) {
  commands_.push_back({cli, std::move(run), spreads_over_ranks});
}

const Command& CommandRegistry::Chosen() const {
  // A nested command is registered after its parent and parses with it: the last wins.
  for (auto it = commands_.rbegin(); it != commands_.rend(); ++it) {
    if (it->cli->parsed()) return *it;
  }
  throw std::logic_error("no command was parsed");
}

const CLI::Validator kSeed(
    [](std::string& text) -> std::string {
      const auto first = text.find_first_not_of(" \t");
      if (first != std::string::npos && (text[first] == '-' || text[first] == '+')) {
        return "a seed is an integer 0 ... 18446744073709551615 without a sign, got '" + text + "'";
      }
      return "";
    },
    "SEED");

const CLI::Validator kOutPath(
    [](std::string& text) -> std::string {
      return text.empty() ? "an empty path is refused, expected the name of a file or folder" : "";
    },
    "PATH");

const CLI::Validator kIntegrator(
    [](std::string& text) -> std::string {
      try {
        ParseIntegratorScheme(text);
        return "";
      } catch (const std::invalid_argument& e) {
        return e.what();
      }
    },
    "NAME");

// A count of at least one (CLI::PositiveNumber's message prints the largest double in full).
const CLI::Validator kAtLeastOne(
    [](std::string& text) -> std::string {
      int value = 0;
      if (CLI::detail::lexical_cast(text, value) && value >= 1) return "";
      return "must be an integer >= 1, got '" + text + "'";
    },
    "N >= 1");

CLI::Option* AddThreadsOption(CLI::App* command, int* threads, const std::string& description) {
  *threads = DefaultThreadCount();
  return command->add_option("--threads", *threads, description + " (default: the cores available)")
      ->capture_default_str()
      ->check(kAtLeastOne);
}

CLI::Option* ShowDefault(CLI::Option* option, const std::string& text) { return option->default_str(text); }

}  // namespace safedock::apps
