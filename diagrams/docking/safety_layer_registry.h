#pragma once
/// @file
/// SafetyLayerRegistry: the safety filters of the docking loop, by name.

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "safedock/diagrams/docking/safety_filter_choice.h"
#include "safedock/diagrams/docking/safety_layer.h"

namespace safedock {

class SafetyFilter;

/// Maps a filter's name to its settings' schema and a factory of its SafetyLayer.
/// Scenario files (`safety_filter: {kind: NAME, ...}`), the command line
/// (`--filter NAME`) and Python (`filter="NAME"`) all choose filters through it.
/// The process has one (Global()), holding the built-in filters; a program adds its
/// own with RegisterSafetyFilter() before it loads scenarios that name them.
/// Thread-safe.
class SafetyLayerRegistry {
 public:
  /// Makes the layer for a loop of `scenario`, whose settings are `values`
  /// (resolved and range-checked against the entry's schema).
  using Factory = std::function<std::unique_ptr<SafetyLayer>(const DockingScenario& scenario,
                                                             const SafetyFilterValues& values)>;
  /// One registered filter.
  struct Entry {
    std::string name;                           ///< [a-z0-9_]+, unique
    std::string summary;                        ///< one line for --help and docs
    std::vector<SafetyFilterSetting> settings;  ///< its keys under `safety_filter`
    Factory make;                               ///< not null
  };

  /// The process's registry, with the built-in filters registered.
  static SafetyLayerRegistry& Global();

  /// Adds `entry`. Throws std::invalid_argument for a bad or taken name, a setting
  /// key given twice or named "kind", a default outside its range, or no factory.
  void Add(Entry entry);
  /// Adds a memoryless SafetyFilter under `name`: `make` builds it from the scenario
  /// and its settings, and SafetyFilterLayer runs it in a SafetyFilterBlock with a
  /// FunnelMonitor beside it; `contract` says what it promises. Throws as Add().
  void AddSafetyFilter(
      std::string name, std::string summary, std::vector<SafetyFilterSetting> settings, SafetyContract contract,
      std::function<std::shared_ptr<const SafetyFilter>(const DockingScenario&, const SafetyFilterValues&)> make);
  /// The entry named `name`, or null.
  const Entry* Find(const std::string& name) const;
  /// The entry named `name`; throws std::invalid_argument naming it and the
  /// registered names.
  const Entry& Get(const std::string& name) const;
  /// The registered names, in registration order.
  std::vector<std::string> Names() const;
  /// "a, b, c or d": the names for messages.
  std::string NamesText() const;

 private:
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<const Entry>> entries_;
};

/// Adds `entry` to the global registry (SafetyLayerRegistry::Global().Add).
void RegisterSafetyFilter(SafetyLayerRegistry::Entry entry);

/// Adds a memoryless SafetyFilter to the global registry (AddSafetyFilter()).
void RegisterSafetyFilter(
    std::string name, std::string summary, std::vector<SafetyFilterSetting> settings, SafetyContract contract,
    std::function<std::shared_ptr<const SafetyFilter>(const DockingScenario&, const SafetyFilterValues&)> make);

/// What is wrong with a SafetyFilterChoice: the key path it is about
/// ("safety_filter.kind", "safety_filter.k0") and the message.
struct SafetyFilterChoiceProblem {
  std::string path;
  std::string message;
};
/// The first problem of `choice` against its registration (an unknown kind, an
/// unknown setting, a value out of range), or nothing.
std::optional<SafetyFilterChoiceProblem> SafetyFilterChoiceError(const SafetyFilterChoice& choice);

/// The settings of `choice` against its registration: throws std::invalid_argument
/// "safety_filter.KEY = VALUE is out of range, expected RANGE" (or naming an unknown
/// kind or key and the allowed ones).
SafetyFilterValues ResolveSafetyFilterSettings(const SafetyFilterChoice& choice);

/// The contract of the filter registered as `name` (with its default settings, on the
/// paper's scenario), or nothing for a name not registered (a SafetyFilter handed to
/// one loop through DockingLoopOptions::filter states none). Cached per name.
std::optional<SafetyContract> RegisteredContract(const std::string& name);

/// The layer `scenario.safety_filter` names, made by its registered factory.
std::unique_ptr<SafetyLayer> MakeSafetyLayer(const DockingScenario& scenario);

}  // namespace safedock
