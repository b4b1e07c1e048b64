#include "safedock/diagrams/docking/control_barrier_layer.h"

#include <limits>
#include <memory>

#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"
#include "safedock/systems/control/control_barrier_filter.h"
#include "safedock/systems/docking/satellite_acceleration_model.h"

namespace safedock {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<SafetyFilterSetting> Settings() {
  const ControlBarrierGains defaults;
  return {
      {"k0", defaults.k0, 0.0, kInf, false, false, "1/s^2", "h'' + k1 h' + k0 h >= 0 (poles p1, p2: k0 = p1 p2)"},
      {"k1", defaults.k1, 0.0, kInf, false, false, "1/s", "(k1 = p1 + p2)"},
      {"margin", defaults.margin, 0.0, 1.0, true, false, "", "keeps |e| <= (1 - margin)/phi"},
  };
}

SafetyContract Contract() {
  SafetyContract c;
  c.bounds_e1 = true;
  c.assumptions = "the nominal model (the filter's SatelliteAccelerationModel), exact measurements, unsaturated inputs";
  c.intervention = "an onset of the barrier constraint binding (activity > 0)";
  return c;
}

}  // namespace

void RegisterControlBarrierLayer(SafetyLayerRegistry& registry) {
  registry.AddSafetyFilter(
      kControlBarrierName, "the exponential control barrier function filter on the funnel (|e1| only)", Settings(),
      Contract(), [](const DockingScenario& scenario, const SafetyFilterValues& v) {
        const ControlBarrierGains gains{v.Get("k0"), v.Get("k1"), v.Get("margin")};
        return std::make_shared<ControlBarrierFilter>(std::make_shared<SatelliteAccelerationModel>(),
                                                      FunnelFromSpec(scenario.funnel), gains, kControlBarrierName);
      });
}

}  // namespace safedock
