// The registration of the worked example: one call, its settings' schema, its contract.
#include "joint_pd_filter.h"

#include <limits>
#include <memory>

#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"

namespace safedock::example {

void RegisterJointPdFilter() {
  const double inf = std::numeric_limits<double>::infinity();
  SafetyContract contract;  // it promises nothing: verify measures how often the error still leaves
  contract.assumptions = "none stated (a heuristic pull-back on the joints)";
  contract.intervention = "an onset of the blend weight w > 0 (|e1| above 0.5)";
  RegisterSafetyFilter(
      "joint_pd", "a PD pull-back on the joints near the funnel's boundary (the docs' worked example)",
      {{"kp", 4.0, 0.0, inf, false, false, "1/s^2", "proportional gain on the joint error"},
       {"kd", 4.0, 0.0, inf, true, false, "1/s", "derivative gain on the joint error rate"}},
      contract, [](const DockingScenario& scenario, const SafetyFilterValues& settings) {
        return std::make_shared<JointPdFilter>(FunnelFromSpec(scenario.funnel), settings.Get("kp"),
                                               settings.Get("kd"));
      });
}

}  // namespace safedock::example
