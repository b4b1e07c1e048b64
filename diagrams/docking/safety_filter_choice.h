#pragma once
/// @file
/// SafetyFilterChoice: the safety filter a scenario names, and the schema of a
/// filter's settings.

#include <map>
#include <string>
#include <vector>

namespace safedock {

namespace config {
struct FieldSpec;
}

/// One numeric setting of a safety filter: a key of the `safety_filter` map of a
/// scenario, its default, its allowed range, its units and what it means.
struct SafetyFilterSetting {
  std::string key;             ///< e.g. "k0" (a YAML key: letters, digits, '_')
  double default_value = 0.0;  ///< used where a scenario leaves the key out
  double lower = 0.0;          ///< the range's lower end (may be -inf)
  double upper = 0.0;          ///< the range's upper end (may be +inf)
  bool lower_inclusive = true;  ///< lower itself is allowed
  bool upper_inclusive = false;  ///< upper itself is allowed
  std::string units;           ///< e.g. "1/s^2"; "" for dimensionless
  std::string doc;             ///< one line, for the scenario's comments and docs

  /// The setting as a field of a run-time schema (common/config_schema.h), whose
  /// checks and range text the two below are.
  config::FieldSpec Spec() const;
  /// Whether `value` lies in the range (NaN never does).
  bool Contains(double value) const;
  /// The range as text, e.g. "0 < k0 < inf" or "0 <= margin < 1".
  std::string RangeText() const;
};

/// A filter's settings, resolved: every key of its schema with the scenario's value
/// or the default. Read by the filter's factory.
class SafetyFilterValues {
 public:
  SafetyFilterValues() = default;
  /// Values for `schema`, taking `given` where it has the key.
  SafetyFilterValues(const std::vector<SafetyFilterSetting>& schema, const std::map<std::string, double>& given);
  /// The value of `key`; throws std::logic_error if the schema has no such key.
  double Get(const std::string& key) const;
  /// Every (key, value) in the schema's order.
  const std::vector<std::pair<std::string, double>>& entries() const { return entries_; }

 private:
  std::vector<std::pair<std::string, double>> entries_;
};

/// The safety filter that guards the learner's input in a docking scenario: a name
/// registered in SafetyLayerRegistry (the paper's "dwell_time_funnel" by default,
/// "none" for the unguarded loop) and the settings given for it. Settings left out
/// take the filter's defaults; SafetyLayerRegistry checks names, keys and ranges.
struct SafetyFilterChoice {
  std::string kind;                         ///< a registered filter's name
  std::map<std::string, double> settings;   ///< the keys given (others: the defaults)

  /// The paper's dwell-time funnel, with default settings.
  SafetyFilterChoice();
  /// `kind` with default settings.
  explicit SafetyFilterChoice(std::string kind) : kind(std::move(kind)) {}
  /// Whether a filter guards the loop (kind is not the unguarded "none").
  bool guarded() const;
};

/// The paper's on/off switch as a choice (`--funnel on|off`, funnel.enabled, Python's
/// funnel=): off is the unguarded "none"; on keeps `current` if it guards, else the
/// paper's dwell-time funnel.
SafetyFilterChoice FunnelSwitched(const SafetyFilterChoice& current, bool on);

}  // namespace safedock
