#pragma once
/// @file
/// `safedock demo`: the built-in default scenario, run end to end.

#include <string>

namespace safedock::apps {

class CommandRegistry;

/// Options of `safedock demo`.
struct DemoOptions {
  std::string out_dir = "results/demo";
  std::string integrator = "cvode-bdf";
};

/// Simulates the satellite while its arm makes a rest-to-rest manoeuvre with no
/// force or torque on the body, writes the trajectory, the momenta (which must stay
/// zero) and figures to out_dir, and prints where they went.
int RunDemo(const DemoOptions& options);

/// Adds `safedock demo` to `registry`.
void AddDemoCommand(CommandRegistry& registry);

}  // namespace safedock::apps
