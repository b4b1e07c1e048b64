// The `safedock` command: every command sets up its subcommand in the registry
// (apps/cli.h); main parses the command line and runs the one chosen.
#include <exception>
#include <iostream>
#include <memory>
#include <string>

#include "cli.h"
#include "demo_command.h"
#include "high_gain_command.h"
#include "learning_commands.h"
#include "mpi_session.h"
#include "plan_command.h"
#include "simulate_command.h"
#include "verify_command.h"
#include "version.h"

namespace {

using namespace safedock::apps;

// Every command family, in the order `safedock --help` lists them.
constexpr CommandSetup kCommands[] = {AddDemoCommand,     AddSimulateCommands, AddCheckHighGainCommand,
                                      AddPlanCommand,     AddLearningCommands, AddVerifyCommand};

// Prints an error of a command and returns `code`. Several ranks: "safedock: error
// (rank R of N): ..." and MPI_Abort, so that the other ranks end too instead of waiting
// in a collective for this one.
int Fail(const MpiSession& session, const std::exception& e, int code) {
  if (session.size() == 1) {
    std::cerr << "safedock: error: " << e.what() << "\n";
    return code;
  }
  // One write: piecewise writes of an unbuffered stream interleave with the other ranks' output.
  const std::string line = "safedock: error (rank " + std::to_string(session.rank()) + " of " +
                           std::to_string(session.size()) + "): " + e.what() + "\n";
  std::cerr.write(line.data(), static_cast<std::streamsize>(line.size()));
  std::cerr.flush();
  session.Abort(code);
}

// Runs the chosen command; refuses one that does not spread over ranks when this
// process is one of several (every rank would run it whole and write the same files).
int Run(const Command& command, const MpiSession& session) {
  if (!command.spreads_over_ranks && session.size() > 1) {
    throw UsageError("safedock " + command.cli->get_name() + " runs as one process, not on " +
                     std::to_string(session.size()) +
                     " MPI ranks (only train, verify and experiment spread over ranks)");
  }
  return command.run(session);
}

}  // namespace

int main(int argc, char** argv) {
  std::unique_ptr<MpiSession> session;
  try {
    session = std::make_unique<MpiSession>(&argc, &argv);
  } catch (const std::exception& e) {
    std::cerr << "safedock: error: " << e.what() << "\n";
    return kExitError;
  }
  CLI::App app{"safedock: Drake-style block diagrams for safe learning of satellite docking manoeuvres"};
  app.require_subcommand(1);
  app.set_version_flag("--version", VersionText(), "Print the version and the build options, then exit");
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "safedock: error: " + std::string(e.what()) + "\nRun with --help for more information.\n";
  });
  CommandRegistry registry(app);
  for (const CommandSetup setup : kCommands) setup(registry);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the usage error or the help (rank 0 only): --help and --version exit 0, the rest 2.
    const int code = session->is_root() ? app.exit(e) : e.get_exit_code();
    return code == 0 ? kExitSuccess : kExitUsage;
  }
  try {
    return Run(registry.Chosen(), *session);
  } catch (const UsageError& e) {
    return Fail(*session, e, kExitUsage);
  } catch (const std::exception& e) {
    return Fail(*session, e, kExitError);
  }
}
