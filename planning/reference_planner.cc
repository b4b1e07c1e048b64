#include "safedock/planning/reference_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

#include "safedock/common/csv.h"
#include "safedock/common/format.h"
#include "safedock/common/input_file.h"
#include "safedock/common/trajectories/reference_file.h"

namespace safedock {

namespace {

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The smallest funnel radius over [0, t_end], sampled every dt and at t_end (exact for
// a profile: its knots and ends).
double MinRadius(const FunnelFunction& funnel, double t_end, double dt) {
  if (const FunnelProfile* p = funnel.profile()) return 1.0 / p->max_phi();
  double r = funnel.radius(t_end);
  for (double t = 0.0; t < t_end; t += dt) r = std::min(r, funnel.radius(t));
  return r;
}

// Checked before the certificate samples [0, horizon]: an infinite one never ends.
void CheckPlanOptions(const ReferencePlanOptions& options) {
  const auto positive = [](double value, const char* name) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument(std::string("PlanReference: ") + name + " = " + FormatForMessage(value) +
                                  " is out of range, expected 0 < " + name + " < inf");
    }
  };
  positive(options.smoother.duration, "smoother.duration");
  positive(options.certificate_dt, "certificate_dt");
  if (!(options.horizon >= 0.0) || !std::isfinite(options.horizon)) {
    throw std::invalid_argument("PlanReference: horizon = " + FormatForMessage(options.horizon) +
                                " is out of range, expected 0 <= horizon < inf (0: the duration)");
  }
}

}  // namespace

ReferencePlan PlanReference(const CollisionWorld& world, const ReferencePlanOptions& options) {
  CheckPlanOptions(options);
  ReferencePlan plan;
  const Scene& scene = world.scene();
  const TubeCertificate certificate(scene.chaser);
  const double horizon = options.horizon > 0.0 ? options.horizon : options.smoother.duration;
  const double t_end = std::max(horizon, options.smoother.duration);
  plan.max_radius = TubeCertificate::MaxRadius(options.funnel, 0.0, t_end, options.certificate_dt);
  // A time-varying funnel: the path (no time in OMPL) keeps the tightest tube's
  // margins, the spline each time's own (SmootherOptions::tube_radius).
  const double min_radius = MinRadius(options.funnel, t_end, options.certificate_dt);
  const bool varying = min_radius < plan.max_radius * (1.0 - 1e-12);
  plan.margins = certificate.PairMargins(world, varying ? min_radius : plan.max_radius).array() + options.extra_margin;

  auto t0 = std::chrono::steady_clock::now();
  PlannerOptions planner_options = options.planner;
  planner_options.margins = plan.margins;
  const ArmPathPlanner planner(world, planner_options);
  plan.start = scene.start;
  plan.goal = options.goal ? *options.goal : planner.GoalFromGrasp(scene.start);
  plan.path = planner.Plan(plan.start, plan.goal);
  plan.plan_time = Since(t0);

  t0 = std::chrono::steady_clock::now();
  SmootherOptions smoother_options = options.smoother;
  smoother_options.margins = plan.margins;
  if (varying) {
    smoother_options.margins = Eigen::VectorXd::Constant(plan.margins.size(), options.extra_margin);
    smoother_options.tube_gains = certificate.PairMargins(world, 1.0);
    const FunnelFunction funnel = options.funnel;
    const double dt = options.certificate_dt;  // the largest radius within a certificate step of t
    smoother_options.tube_radius = [funnel, dt](double t) {
      return TubeCertificate::MaxRadius(funnel, std::max(0.0, t - dt), t + dt, dt);
    };
  }
  const SplineSmoother smoother(world, smoother_options);
  plan.smoothing = smoother.Smooth(plan.path);
  plan.smooth_time = Since(t0);

  t0 = std::chrono::steady_clock::now();
  plan.funnel = options.funnel;
  if (options.shaping) {
    plan.funnel = FunnelFunction::Profile(ShapeFunnel(world, *plan.smoothing.spline, certificate, horizon, *options.shaping));
  }
  plan.certificate = certificate.Certify(world, *plan.smoothing.spline, plan.funnel, horizon, options.certificate_dt,
                                         options.bound);
  plan.certify_time = Since(t0);
  return plan;
}

std::string ReferencePlanYaml(const ReferencePlan& plan, const CollisionWorld& world,
                              const ReferencePlanOptions& options) {
  std::ostringstream out;
  const auto f = [](double v) { return FormatDouble(v); };
  const auto v3 = [&](const Eigen::Vector3d& v) { return "[" + f(v[0]) + ", " + f(v[1]) + ", " + f(v[2]) + "]"; };
  out << "# Planned by `safedock plan`: an OMPL path, smoothed by Ipopt into a C2 piecewise quintic,\n"
         "# with the tube certificate of its funnel (docs/planning.md).\n";
  out << ReferenceFileYaml(*plan.smoothing.spline);
  out << "funnel: " << FunnelPhiYaml(plan.funnel) << "  # the certified funnel (a scenario's funnel.phi)\n";
  out << "scene:  # planned in (the scene format of docs/planning.md)\n";
  std::istringstream scene(SceneToYaml(world.scene()));
  for (std::string line; std::getline(scene, line);) out << "  " << line << "\n";
  const CertificateResult& c = plan.certificate;
  out << "certificate:\n"
      << "  certified: " << (c.certified ? "true" : "false") << "\n"
      << "  summary: \"" << c.Summary() << "\"\n"
      << "  interval: [" << f(c.t_begin) << ", " << f(c.t_end) << "]  # s\n"
      << "  dt: " << f(c.dt) << "  # s\n"
      << "  max_funnel_radius: " << f(plan.max_radius) << "  # of the funnel the path and spline keep clear of\n"
      << "  bound: " << (c.bound == TubeBound::kLocal ? "local" : "global") << "\n"
      << "  lipschitz: {body: " << f(c.lipschitz.body) << ", link1: " << f(c.lipschitz.link1)
      << ", link2: " << f(c.lipschitz.link2) << ", link2_in_body: " << f(c.lipschitz.link2_in_body)
      << "}  # m per unit |e|\n"
      << "  min_slack: " << f(c.min_slack) << "  # m\n"
      << "  min_slack_time: " << f(c.min_slack_time) << "  # s\n";
  if (!c.certified) {
    out << "  failure: {time: " << f(c.failure_time) << ", pair: " << c.failure_pair
        << ", clearance: " << f(c.failure_distance) << ", needed: " << f(c.failure_needed) << "}\n";
  }
  out << "plan:\n"
      << "  planner: " << plan.path.planner << "\n"
      << "  seed: " << options.planner.seed << "\n"
      << "  max_iterations: " << options.planner.max_iterations << "  # 0: until the time limit\n"
      << "  iterations: " << plan.path.iterations << "\n"
      << "  start: " << v3(plan.start) << "  # rad\n"
      << "  goal: " << v3(plan.goal) << "  # rad\n"
      << "  path_waypoints: " << plan.path.waypoints.size() << "\n"
      << "  path_length: " << f(plan.path.length) << "  # rad\n"
      << "  duration: " << f(options.smoother.duration) << "  # s\n"
      << "  max_velocity: " << f(options.smoother.max_velocity) << "  # rad/s\n"
      << "  max_acceleration: " << f(options.smoother.max_acceleration) << "  # rad/s^2\n"
      << "  objective: " << f(plan.smoothing.objective) << "  # integral of |q2_ddot|^2, rad^2/s^3\n"
      << "  ipopt_status: " << plan.smoothing.status << "\n"
      << "  ipopt_iterations: " << plan.smoothing.iterations << "\n"
      << "  margins:\n";
  for (size_t p = 0; p < world.pairs().size(); ++p) {
    out << "    " << world.pairs()[p].name << ": " << f(plan.margins[static_cast<Eigen::Index>(p)]) << "  # m\n";
  }
  out << "  times: {plan: " << f(plan.plan_time) << ", smooth: " << f(plan.smooth_time)
      << ", certify: " << f(plan.certify_time) << "}  # s\n";
  return out.str();
}

std::optional<Scene> LoadReferenceScene(const std::string& path) {
  RequireRegularFile(path, "reference file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": cannot read the reference file: " + e.what());
  }
  if (!root.IsMap() || !root["scene"]) return std::nullopt;
  YAML::Emitter text;
  text << root["scene"];
  return ParseScene(text.c_str(), path + " (its scene: block)");
}

std::string FunnelPhiYaml(const FunnelFunction& funnel) {
  const auto list = [](const std::vector<double>& v) {
    std::string out = "[";
    for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + FormatDouble(v[i]);
    return out + "]";
  };
  if (const FunnelProfile* p = funnel.profile()) {
    return "{type: profile, times: " + list(p->times()) + ", values: " + list(p->phis()) + "}";
  }
  if (funnel.phi_dot(0.0) == 0.0 && funnel.phi(0.0) == funnel.phi(1e9)) {
    return "{type: constant, value: " + FormatDouble(funnel.phi(0.0)) + "}";
  }
  throw std::invalid_argument("FunnelPhiYaml: only constant and profile funnels are written");
}

std::string ReferencePlanCsv(const ReferencePlan& plan, const CollisionWorld& world, double dt) {
  std::ostringstream out;
  out << "t,theta1_ref,psi1_ref,theta2_ref,theta1_ref_dot,psi1_ref_dot,theta2_ref_dot,theta1_ref_ddot,psi1_ref_ddot,"
         "theta2_ref_ddot,clearance,needed,slack,radius,largest_radius\n";
  const QuinticSpline& s = *plan.smoothing.spline;
  const CertificateResult& c = plan.certificate;
  Eigen::VectorXd y(9), yd(9), ydd(9), d;
  const int n = static_cast<int>(std::ceil(s.end_time() / dt));
  for (int i = 0; i <= n; ++i) {
    const double t = std::min(s.end_time(), i * dt);
    s.Evaluate(t, y, yd, ydd);
    world.Distances(Eigen::Vector3d(y.tail<3>()), &d);
    // The certificate's sample at (or just before) t.
    double needed = 0.0, slack = 0.0, largest = 0.0;
    if (!c.samples.empty()) {
      const size_t k = std::min(c.samples.size() - 1, static_cast<size_t>(std::max(0.0, std::floor((t - c.t_begin) / c.dt + 1e-9))));
      needed = c.samples[k].needed;
      slack = c.samples[k].distance - c.samples[k].needed;
      largest = c.samples[k].largest_radius;
    }
    out << FormatDouble(t);
    for (int j = 6; j < 9; ++j) out << "," << FormatDouble(y[j]);
    for (int j = 6; j < 9; ++j) out << "," << FormatDouble(yd[j]);
    for (int j = 6; j < 9; ++j) out << "," << FormatDouble(ydd[j]);
    out << "," << FormatDouble(d.minCoeff()) << "," << FormatDouble(needed) << "," << FormatDouble(slack) << ","
        << FormatDouble(plan.funnel.radius(t)) << "," << FormatDouble(largest) << "\n";
  }
  return out.str();
}

}  // namespace safedock
