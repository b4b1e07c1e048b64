#include "safedock/planning/docking/docking_planning.h"

#include <Eigen/Core>

#include "safedock/planning/scene_clearance.h"

namespace safedock {

std::shared_ptr<const ConfigurationClearance> ScenarioClearance(const DockingScenario& scenario) {
  if (scenario.reference == "paper") return nullptr;
  return LoadReferenceClearance(scenario.reference);
}

std::string PlannedScenarioYaml(const ReferencePlan& plan, const std::string& reference_path) {
  DockingScenario s;
  s.reference = reference_path;
  s.horizon = plan.certificate.t_end;
  if (const FunnelProfile* profile = plan.funnel.profile()) {
    s.funnel.kind = FunnelSpec::Kind::kProfile;
    s.funnel.profile = std::make_shared<const FunnelProfile>(*profile);
  } else {
    s.funnel.kind = FunnelSpec::Kind::kConstant;
    s.funnel.phi = plan.funnel.phi(0.0);
  }
  Eigen::VectorXd y(9), yd(9), ydd(9);
  plan.smoothing.spline->Evaluate(plan.smoothing.spline->start_time(), y, yd, ydd);
  s.initial_state.head<9>() = y;
  s.initial_state.tail<9>() = yd;
  return "# Written by `safedock plan` beside its reference: " + plan.certificate.Summary() + "\n" +
         DockingScenarioToYaml(s);
}

}  // namespace safedock
