#pragma once
// RunCli: runs the `safedock` command (path SAFEDOCK_CLI, set by CMake) as a process.
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include <catch2/catch.hpp>

namespace safedock::testing {

/// What a run printed (stdout and stderr together) and its exit code.
struct CliRun {
  int exit_code;
  std::string output;
};

/// Runs `safedock <args>` through the shell and waits for it.
inline CliRun RunCli(const std::string& args) {
  const std::string command = std::string(SAFEDOCK_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string output;
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), output};
}

}  // namespace safedock::testing
