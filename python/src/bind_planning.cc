// plan(): a collision-free, smoothed and certified docking reference from Python
// (planning/reference_planner.h, docs/planning.md).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>

#include "bindings.h"
#include "numpy_conversions.h"
#include "safedock/planning/reference_planner.h"
#include "safedock/planning/scene.h"
#include "safedock/diagrams/docking/docking_diagram.h"

namespace py = pybind11;

namespace safedock::python {
namespace {

// The scene argument: None (the built-in scene), a path, or YAML text (holding a newline).
Scene SceneFrom(const std::optional<std::string>& scene) {
  if (!scene) return DefaultDockingScene();
  if (scene->find('\n') != std::string::npos) return ParseScene(*scene, "<scene>");
  return LoadScene(*scene);
}

py::dict CertificateDict(const CertificateResult& c) {
  py::dict d;
  d["certified"] = c.certified;
  d["failure_time"] = c.failure_time;
  d["failure_pair"] = c.failure_pair;
  d["failure_distance"] = c.failure_distance;
  d["failure_needed"] = c.failure_needed;
  d["min_slack"] = c.min_slack;
  d["min_slack_time"] = c.min_slack_time;
  d["t_begin"] = c.t_begin;
  d["t_end"] = c.t_end;
  d["dt"] = c.dt;
  d["summary"] = c.Summary();
  return d;
}

// {"t", "y_ref" (n, 3), "y_ref_dot", "y_ref_ddot"} every `dt` over the spline's span.
py::dict SampleSpline(const Trajectory& spline, double dt) {
  const int n = static_cast<int>(std::floor((spline.end_time() - spline.start_time()) / dt + 1e-9)) + 1;
  py::array_t<double> t(n), y({n, spline.size()}), yd({n, spline.size()}), ydd({n, spline.size()});
  Eigen::VectorXd v(spline.size()), vd(spline.size()), vdd(spline.size());
  for (int i = 0; i < n; ++i) {
    const double ti = spline.start_time() + i * dt;
    spline.Evaluate(ti, v, vd, vdd);
    t.mutable_at(i) = ti;
    for (int j = 0; j < spline.size(); ++j) {
      y.mutable_at(i, j) = v[j];
      yd.mutable_at(i, j) = vd[j];
      ydd.mutable_at(i, j) = vdd[j];
    }
  }
  py::dict d;
  d["t"] = t;
  d["y_ref"] = y;
  d["y_ref_dot"] = yd;
  d["y_ref_ddot"] = ydd;
  return d;
}

py::dict Plan(const std::optional<std::string>& scene_arg, py::handle goal, double duration, const std::string& planner,
              std::uint64_t seed, std::optional<double> phi, std::optional<DockingScenario> scenario, double time_limit,
              int iterations, double extra_margin, double sample_dt) {
  const Scene scene = SceneFrom(scene_arg);
  const CollisionWorld world(scene);
  ReferencePlanOptions options;
  if (!goal.is_none()) options.goal = Eigen::Vector3d(ToFiniteVector(goal, 3, "goal (theta1, psi1, theta2) [rad]"));
  options.planner.planner = planner;
  options.planner.seed = seed;
  options.planner.time_limit = time_limit;
  options.planner.max_iterations = iterations;
  options.smoother.duration = duration;
  options.extra_margin = extra_margin;
  if (scenario) {
    options.funnel = MakeScenarioFunnel(*scenario);
    options.horizon = scenario->horizon;
  } else if (phi) {
    options.funnel = FunnelFunction::Constant(*phi);
  }
  ReferencePlan plan;
  {
    py::gil_scoped_release release;
    plan = PlanReference(world, options);
  }
  py::dict out;
  out["start"] = ToArray(plan.start);
  out["goal"] = ToArray(plan.goal);
  out["max_radius"] = plan.max_radius;
  out["margins"] = ToArray(plan.margins);
  out["certificate"] = CertificateDict(plan.certificate);
  out["reference"] = SampleSpline(*plan.smoothing.spline, sample_dt);
  out["reference_yaml"] = ReferencePlanYaml(plan, world, options);
  out["ipopt_status"] = plan.smoothing.status;
  out["path_length"] = plan.path.length;
  out["plan_time"] = plan.plan_time;
  out["smooth_time"] = plan.smooth_time;
  out["certify_time"] = plan.certify_time;
  return out;
}

}  // namespace

void BindPlanning(py::module_& m) {
  m.def("plan", &Plan, py::arg("scene") = py::none(), py::arg("goal") = py::none(), py::arg("duration") = 30.0,
        py::arg("planner") = "rrtconnect", py::arg("seed") = 1, py::arg("phi") = py::none(),
        py::arg("scenario") = py::none(), py::arg("time_limit") = 1.0, py::arg("iterations") = 0,
        py::arg("extra_margin") = 0.02, py::arg("sample_dt") = 0.05,
        "Plans a docking reference (planning/reference_planner.h): an OMPL path, an Ipopt C2 spline and the "
        "certificate that the funnel tube around it stays clear.\n\n"
        "scene: None (built-in), a scene file path or scene YAML text; goal: 3 joint angles [rad] (None: from the "
        "grasp); duration [s]; planner: rrtconnect, rrtstar, bitstar or prmstar; phi: a constant funnel's phi "
        "[1/rad], or scenario: a DockingScenario whose funnel and horizon are used; iterations > 0 makes the search "
        "independent of the machine's speed.\n"
        "Returns {'start', 'goal', 'certificate': {...}, 'reference': {'t', 'y_ref', 'y_ref_dot', 'y_ref_ddot'} "
        "every sample_dt s, 'reference_yaml' (a scenario's `reference:` file), timings}. Raises RuntimeError "
        "(PlanningError) when no plan exists.");
}

}  // namespace safedock::python
