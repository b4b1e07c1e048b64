#include "safedock/diagrams/docking/safety_filter_choice.h"

#include <cmath>
#include <stdexcept>

#include "safedock/common/config_schema.h"
#include "safedock/diagrams/docking/funnel_layers.h"
#include "safedock/diagrams/docking/no_safety_layer.h"

namespace safedock {

config::FieldSpec SafetyFilterSetting::Spec() const {
  config::FieldSpec spec;
  spec.key = key;
  spec.kind = config::FieldKind::kDouble;
  spec.range.lower = config::RangeEnd{lower, !lower_inclusive};
  spec.range.upper = config::RangeEnd{upper, !upper_inclusive};
  spec.units = units;
  spec.doc = doc;
  return spec;
}

bool SafetyFilterSetting::Contains(double v) const { return !config::CheckFieldNumber(Spec(), v); }

std::string SafetyFilterSetting::RangeText() const { return config::DescribeRange(Spec()); }

SafetyFilterValues::SafetyFilterValues(const std::vector<SafetyFilterSetting>& schema,
                                       const std::map<std::string, double>& given) {
  entries_.reserve(schema.size());
  for (const SafetyFilterSetting& s : schema) {
    const auto it = given.find(s.key);
    entries_.emplace_back(s.key, it == given.end() ? s.default_value : it->second);
  }
}

double SafetyFilterValues::Get(const std::string& key) const {
  for (const auto& [k, v] : entries_) {
    if (k == key) return v;
  }
  throw std::logic_error("SafetyFilterValues: no setting '" + key + "' (not in the filter's schema)");
}

SafetyFilterChoice::SafetyFilterChoice() : kind(kDwellTimeFunnelName) {}

bool SafetyFilterChoice::guarded() const { return kind != kNoSafetyFilterName; }

SafetyFilterChoice FunnelSwitched(const SafetyFilterChoice& current, bool on) {
  if (!on) return SafetyFilterChoice(kNoSafetyFilterName);
  return current.guarded() ? current : SafetyFilterChoice();
}

}  // namespace safedock
