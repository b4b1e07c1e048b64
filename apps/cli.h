#pragma once
/// @file
/// The registry in which each command of `safedock` sets up its CLI11 subcommand, and
/// the options many commands take.

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "exit_codes.h"
#include "mpi_session.h"

namespace safedock::apps {

/// One command: its CLI11 subcommand and what runs it once the command line is parsed.
struct Command {
  CLI::App* cli = nullptr;
  std::function<int(const MpiSession&)> run;
  bool spreads_over_ranks = false;  ///< runs on several MPI ranks (train, verify, experiment)
};

/// The commands of `safedock`: each command family adds its subcommands and options
/// (AddDemoCommand, ...), main() parses and runs the one chosen.
class CommandRegistry {
 public:
  /// Commands are added to `app`, the program's parser.
  explicit CommandRegistry(CLI::App& app) : app_(app) {}
  /// The program's parser, the parent of the top-level commands.
  CLI::App& app() { return app_; }
  /// Registers the subcommand `cli` (already added to its parent) and its run function.
  void Add(CLI::App* cli, std::function<int(const MpiSession&)> run, bool spreads_over_ranks = false);
  /// The innermost parsed command (`simulate open-loop` rather than `simulate`); throws
  /// std::logic_error if none was parsed.
  const Command& Chosen() const;

 private:
  CLI::App& app_;
  std::vector<Command> commands_;
};

/// A function adding a family of commands.
using CommandSetup = void (*)(CommandRegistry& registry);

/// A seed: an integer without a sign (CLI11 reads "-1" into a std::uint64_t as 2^64 - 1).
extern const CLI::Validator kSeed;
/// An output path: not empty (DIR/file would be /file, in the file system's root).
extern const CLI::Validator kOutPath;

/// An integrator name (ParseIntegratorScheme: cvode-bdf, cvode-adams, arkode-erk, rk4, dopri5).
extern const CLI::Validator kIntegrator;

/// Adds `--threads` bound to `*threads`, which it sets to DefaultThreadCount() (the
/// cores available, divided among the MPI ranks on this node), shown in --help, >= 1.
CLI::Option* AddThreadsOption(CLI::App* command, int* threads, const std::string& description);
/// Sets the default --help shows for an option whose default is not its variable's
/// value (an empty path standing for a built-in file, an unset override).
CLI::Option* ShowDefault(CLI::Option* option, const std::string& text);

}  // namespace safedock::apps
