#include "plan_command.h"

#include <memory>
#include <stdexcept>

#include "cli.h"

#ifdef SAFEDOCK_WITH_PLANNING
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "docking_runs.h"
#include "safedock/common/atomic_file.h"
#include "safedock/common/format.h"
#include "safedock/common/output_folder.h"
#include "safedock/diagrams/docking/docking_diagram.h"
#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/planning/docking/docking_planning.h"
#include "safedock/planning/reference_figures.h"
#include "safedock/planning/reference_planner.h"
#include "safedock/planning/scene.h"
#endif

namespace safedock::apps {

#ifndef SAFEDOCK_WITH_PLANNING
int RunPlan(const PlanOptions&) {
  throw std::runtime_error("this safedock was built without planning (SAFEDOCK_BUILD_PLANNING=OFF)");
}
#else

namespace {

// Refuses a number option outside 0 < value <= upper (NaN and inf included):
// such a duration or time limit would never end the planning, or overflow.
void RequireInRange(double value, const char* option, double upper, const char* unit) {
  if (!(value > 0.0 && value <= upper)) {
    throw UsageError(std::string(option) + " " + FormatForMessage(value) + " is out of range, expected 0 < " +
                                option + " <= " + FormatForMessage(upper) + " " + unit);
  }
}

// `path` without a ".yaml" or ".yml" ending: REF.csv and the figures go beside REF.yaml.
std::string Stem(std::string path) {
  if (path.size() > 5 && path.substr(path.size() - 5) == ".yaml") path.resize(path.size() - 5);
  else if (path.size() > 4 && path.substr(path.size() - 4) == ".yml") path.resize(path.size() - 4);
  return path;
}

// The funnel and the certificate's options from the command line.
void SetFunnel(const PlanOptions& o, ReferencePlanOptions* options) {
  double largest_phi = o.phi;
  if (!o.scenario.empty()) {
    const DockingScenario s = LoadScenarioFile(o.scenario);
    options->funnel = MakeScenarioFunnel(s);
    options->horizon = s.horizon;
    largest_phi = 1.0 / TubeCertificate::MaxRadius(options->funnel, 0.0, s.horizon, 0.01);
  } else {
    if (!(o.phi > 0.0) || !std::isfinite(o.phi)) throw UsageError("--phi " + FormatForMessage(o.phi) + " must be > 0 and finite");
    options->funnel = FunnelFunction::Constant(o.phi);
  }
  if (o.bound != "local" && o.bound != "global") {
    throw UsageError("--bound is '" + o.bound + "', expected local or global");
  }
  options->bound = o.bound == "local" ? TubeBound::kLocal : TubeBound::kGlobal;
  if (o.shape_funnel) {
    RequireInRange(o.min_phi, "--min-phi", 1e12, "1/(m, rad)");
    RequireInRange(o.max_log_rate, "--max-log-rate", 1e12, "1/s");
    RequireInRange(o.knot_spacing, "--knot-spacing", kMaxPlanDuration, "s");
    if (o.min_phi > largest_phi) {
      throw UsageError("--min-phi " + FormatForMessage(o.min_phi) + " exceeds the funnel's largest phi " +
                                  FormatForMessage(largest_phi) + " (--phi or the scenario's), expected min-phi <= phi");
    }
    FunnelShapingOptions shaping;
    shaping.min_phi = o.min_phi;
    shaping.max_phi = largest_phi;
    shaping.max_log_rate = o.max_log_rate;
    shaping.knot_spacing = o.knot_spacing;
    shaping.extra_margin = o.extra_margin;
    shaping.bound = options->bound;
    options->shaping = shaping;
  }
}

// Refuses options out of range (UsageError) before any work.
void CheckPlanOptions(const PlanOptions& o) {
  if (o.out.empty()) throw UsageError("--out is required");
  RequireInRange(o.duration, "--duration", kMaxPlanDuration, "s");
  RequireInRange(o.time_limit, "--time-limit", kMaxPlanTimeLimit, "s");
  if (o.iterations < 0) {
    throw UsageError("--iterations " + std::to_string(o.iterations) +
                     " is out of range, expected >= 0 (0: until the time limit)");
  }
  if (o.planner != "rrtconnect" && o.planner != "rrtstar" && o.planner != "bitstar" && o.planner != "prmstar") {
    throw UsageError("--planner: planner '" + o.planner + "' is unknown, expected rrtconnect, rrtstar, bitstar or prmstar");
  }
  if (!o.goal.empty() && o.goal.size() != 3) {
    throw UsageError("--goal takes 3 numbers (theta1 psi1 theta2 in rad), got " + std::to_string(o.goal.size()));
  }
}

}  // namespace

int RunPlan(const PlanOptions& o) {
  CheckPlanOptions(o);
  // Refuses an --out that is a folder (or in use) before planning; the files appear together on Commit.
  OutputFolder out = OutputFolder::FilesBeside(o.out);
  const Scene scene = o.scene.empty() ? DefaultDockingScene() : LoadScene(o.scene);
  const CollisionWorld world(scene);
  ReferencePlanOptions options;
  if (!o.goal.empty()) options.goal = Eigen::Vector3d(o.goal[0], o.goal[1], o.goal[2]);
  options.planner.planner = o.planner;
  options.planner.seed = o.seed;
  options.planner.time_limit = o.time_limit;
  options.planner.max_iterations = o.iterations;
  options.smoother.duration = o.duration;
  options.smoother.max_velocity = o.max_velocity;
  options.smoother.max_acceleration = o.max_acceleration;
  options.extra_margin = o.extra_margin;
  SetFunnel(o, &options);
  std::printf("planning: %s scene, %s, seed %llu, duration %g s\n",
              o.scene.empty() ? "built-in" : o.scene.c_str(), o.planner.c_str(),
              static_cast<unsigned long long>(o.seed), o.duration);
  const ReferencePlan plan = PlanReference(world, options);
  std::printf("  goal (%.4f, %.4f, %.4f) rad; path: %zu waypoints, %.3f rad, plan %.1f ms\n", plan.goal[0], plan.goal[1],
              plan.goal[2], plan.path.waypoints.size(), plan.path.length, 1e3 * plan.plan_time);
  if (o.iterations > 0 && plan.path.stopped_by_time) {
    std::fflush(stdout);
    Warn("the time limit (" + FormatForMessage(o.time_limit) + " s) ended the search after " +
         std::to_string(plan.path.iterations) + " of " + std::to_string(o.iterations) +
         " iterations, so the path depends on this machine's speed; raise --time-limit for a reproducible plan");
  }
  std::printf("  spline: %zu pieces, Ipopt %s in %d iterations, smooth %.1f ms; max |v| %.4f rad/s, max |a| %.4f rad/s^2\n",
              plan.smoothing.spline->knots().size() - 1, plan.smoothing.status.c_str(), plan.smoothing.iterations,
              1e3 * plan.smooth_time, plan.smoothing.dense_max_velocity, plan.smoothing.dense_max_acceleration);
  if (const FunnelProfile* p = plan.funnel.profile()) {
    std::printf("  shaped funnel: %zu knots, phi in [%.4g, %.4g] (radius %.4g to %.4g), |phi'|/phi <= %.4g 1/s\n",
                p->times().size(), p->min_phi(), p->max_phi(), 1.0 / p->max_phi(), 1.0 / p->min_phi(),
                p->max_log_rate_bound());
  }
  std::printf("  certificate (%s bound; path and spline kept clear of radius %.4f): %s, %.1f ms\n",
              o.bound.c_str(), plan.max_radius, plan.certificate.Summary().c_str(), 1e3 * plan.certify_time);

  const std::string name = std::filesystem::path(out.final_path()).filename().string();
  const std::string stem = out.File(Stem(name)), final_stem = Stem(out.final_path());
  const std::string csv = stem + ".csv";
  WriteFileAtomically(csv, ReferencePlanCsv(plan, world, 0.05));
  if (o.plots) {
    WriteReferencePlanFigures(plan, world, options.bound, csv, stem);
  }
  const std::string scenario_name = Stem(name) + ".scenario.yaml";
  // The scenario names the reference by its file name: a scenario file's reference is
  // read relative to the scenario's folder, and the two lie side by side.
  WriteFileAtomically(out.File(scenario_name), PlannedScenarioYaml(plan, name));
  // A training config on that scenario, for `safedock train --config` and `experiment --config`.
  WriteFileAtomically(out.File(Stem(name) + ".train.yaml"),
                      "# Written by `safedock plan`: a training config (docs/learning.md) on the planned scenario.\n"
                      "scenario: " + scenario_name + "  # relative to this file\n");
  WriteFileAtomically(out.File(name), ReferencePlanYaml(plan, world, options));
  out.Commit();  // the reference file last: it appears only when everything else is in place
  std::printf("wrote %s, %s, %s, %s%s\n", out.final_path().c_str(), (final_stem + ".scenario.yaml").c_str(),
              (final_stem + ".train.yaml").c_str(), (final_stem + ".csv").c_str(),
              o.plots ? (", " + final_stem + "_joints.png, " + final_stem + "_clearance.png, " + final_stem + "_tube.png, " + final_stem +
                           "_workspace.png").c_str()
                      : "");
  std::fflush(stdout);
  if (!plan.certificate.certified) return NegativeResult("the reference is NOT certified for this funnel (exit status 3)");
  return kExitSuccess;
}

#endif  // SAFEDOCK_WITH_PLANNING

namespace {

// The options of the reference and of the funnel it is certified for.
void AddFunnelOptions(CLI::App* cmd, PlanOptions& o) {
  cmd->add_option("--phi", o.phi, "Constant funnel phi the reference is certified for")->capture_default_str();
  cmd->add_flag("--shape-funnel", o.shape_funnel,
                "Shape a time-varying funnel from the clearance (tight near obstacles, up to --phi; wide where clear)");
  cmd->add_option("--min-phi", o.min_phi, "Widest shaped funnel: smallest phi [1/(m, rad)]")->capture_default_str();
  cmd->add_option("--max-log-rate", o.max_log_rate, "Shaped funnel: bound on |phi'|/phi [1/s]")->capture_default_str();
  cmd->add_option("--knot-spacing", o.knot_spacing, "Shaped funnel: knot spacing [s]")->capture_default_str();
  cmd->add_option("--bound", o.bound, "Certificate's displacement bound: local (Jacobian over the tube) or global")
      ->capture_default_str();
  ShowDefault(cmd->add_option("--scenario", o.scenario, "Docking scenario YAML whose funnel and horizon to certify for"),
              "none: --phi and --duration");
}

}  // namespace

void AddPlanCommand(CommandRegistry& registry) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd =
      registry.app().add_subcommand("plan", "Plan a collision-free, certified docking reference (OMPL, Ipopt, FCL)");
  ShowDefault(cmd->add_option("--scene", o->scene, "Scene YAML"), "the built-in docking scene");
  ShowDefault(cmd->add_option("--goal", o->goal, "Goal joint angles theta1 psi1 theta2 [rad]")->expected(3),
              "IK of the grasp");
  cmd->add_option("--duration", o->duration, "Reference duration [s]")->capture_default_str();
  cmd->add_option("--planner", o->planner, "rrtconnect, rrtstar, bitstar or prmstar")->capture_default_str();
  cmd->add_option("--seed", o->seed, "OMPL seed")->capture_default_str()->check(kSeed);
  cmd->add_option("--time-limit", o->time_limit, "Planning time limit [s]")->capture_default_str();
  cmd->add_option("--iterations", o->iterations,
                  "Planner iteration budget: the same seed then gives the same path on any machine, if the "
                  "time limit does not end the search first (0: plan until the time limit)")
      ->capture_default_str();
  AddFunnelOptions(cmd, *o);
  cmd->add_option("--out", o->out, "Reference YAML to write (REF.csv and PNG figures beside it)")
      ->required()
      ->check(kOutPath);
  registry.Add(cmd, [o](const MpiSession&) { return RunPlan(*o); });
}

}  // namespace safedock::apps
