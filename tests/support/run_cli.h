#pragma once
// RunCli: runs the `safedock` command (path SAFEDOCK_CLI, set by CMake) as a process.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

#include <cstdio>
#include <string>

#include <catch2/catch.hpp>

namespace safedock::testing {

/// What a run printed (stdout and stderr together) and its exit code.
struct CliRun {
  int exit_code;
  std::string output;
};

/// Runs `<shell_prefix> safedock <args>` through the shell (/bin/sh) and waits for it;
/// the prefix sets up the run, e.g. "env PATH=/nonexistent" or "ulimit -f 32;".
inline CliRun RunCliWith(const std::string& shell_prefix, const std::string& args) {
  const std::string command = shell_prefix + " " + std::string(SAFEDOCK_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string output;
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), output};
}

/// Runs `safedock <args>` through the shell and waits for it.
inline CliRun RunCli(const std::string& args) { return RunCliWith("", args); }

/// What a run printed on stdout and on stderr, apart, and its exit code.
struct CliStreams {
  int exit_code;
  std::string out, err;
};

/// Runs `<shell_prefix> safedock <args>` through the shell, stdout and stderr apart
/// (stderr through a temporary file, removed afterwards).
inline CliStreams RunCliStreams(const std::string& args, const std::string& shell_prefix = "") {
  char name[] = "/tmp/safedock_run_cli_stderr.XXXXXX";
  const int fd = ::mkstemp(name);
  REQUIRE(fd >= 0);
  ::close(fd);
  const CliRun run = RunCliWith(shell_prefix, args + " 2>" + name + " #");  // '#': drops RunCliWith's 2>&1
  CliStreams streams{run.exit_code, run.output, ""};
  if (FILE* err = std::fopen(name, "r")) {
    char buffer[512];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, err)) > 0;) streams.err.append(buffer, n);
    std::fclose(err);
  }
  std::remove(name);
  return streams;
}

}  // namespace safedock::testing
