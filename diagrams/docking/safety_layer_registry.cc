#include "safedock/diagrams/docking/safety_layer_registry.h"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include "safedock/common/format.h"
#include "safedock/diagrams/docking/control_barrier_layer.h"
#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/diagrams/docking/funnel_layers.h"
#include "safedock/diagrams/docking/no_safety_layer.h"
#include "safedock/diagrams/docking/safety_filter_layer.h"
#include "safedock/systems/control/safety_filter.h"

namespace safedock {

namespace {

bool IsKey(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

void CheckEntry(const SafetyLayerRegistry::Entry& e) {
  const std::string where = "SafetyLayerRegistry: filter '" + e.name + "'";
  if (!IsKey(e.name)) throw std::invalid_argument(where + ": a name is [a-z0-9_]+");
  if (!e.make) throw std::invalid_argument(where + " has no factory");
  std::set<std::string> keys;
  for (const SafetyFilterSetting& s : e.settings) {
    if (!IsKey(s.key) || s.key == "kind") {
      throw std::invalid_argument(where + ": setting '" + s.key + "' is not a key ([a-z0-9_]+, not 'kind')");
    }
    if (!keys.insert(s.key).second) throw std::invalid_argument(where + ": setting '" + s.key + "' given twice");
    if (!s.Contains(s.default_value)) {
      throw std::invalid_argument(where + ": the default " + s.key + " = " + FormatDouble(s.default_value) +
                                  " is outside its range " + s.RangeText());
    }
  }
}

// The built-in filters: one line each.
void RegisterBuiltins(SafetyLayerRegistry& registry) {
  RegisterFunnelLayers(registry);
  RegisterControlBarrierLayer(registry);
  RegisterNoSafetyLayer(registry);
}

}  // namespace

SafetyLayerRegistry& SafetyLayerRegistry::Global() {
  static SafetyLayerRegistry* registry = [] {
    auto* r = new SafetyLayerRegistry;  // never destroyed: usable from other statics' destructors
    RegisterBuiltins(*r);
    return r;
  }();
  return *registry;
}

void SafetyLayerRegistry::Add(Entry entry) {
  CheckEntry(entry);
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& e : entries_) {
    if (e->name == entry.name) {
      throw std::invalid_argument("SafetyLayerRegistry: a filter named '" + entry.name + "' is registered already");
    }
  }
  entries_.push_back(std::make_shared<const Entry>(std::move(entry)));
}

void SafetyLayerRegistry::AddSafetyFilter(
    std::string name, std::string summary, std::vector<SafetyFilterSetting> settings, SafetyContract contract,
    std::function<std::shared_ptr<const SafetyFilter>(const DockingScenario&, const SafetyFilterValues&)> make) {
  if (!make) throw std::invalid_argument("SafetyLayerRegistry: filter '" + name + "' has no factory");
  Factory factory = [name, contract, make](const DockingScenario& scenario, const SafetyFilterValues& values) {
    return std::make_unique<SafetyFilterLayer>(name, make(scenario, values), contract);
  };
  Add({std::move(name), std::move(summary), std::move(settings), std::move(factory)});
}

const SafetyLayerRegistry::Entry* SafetyLayerRegistry::Find(const std::string& name) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& e : entries_) {
    if (e->name == name) return e.get();  // entries are never removed
  }
  return nullptr;
}

const SafetyLayerRegistry::Entry& SafetyLayerRegistry::Get(const std::string& name) const {
  if (const Entry* e = Find(name)) return *e;
  throw std::invalid_argument("safety filter '" + name + "' is not registered, expected " + NamesText());
}

std::vector<std::string> SafetyLayerRegistry::Names() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> names;
  for (const auto& e : entries_) names.push_back(e->name);
  return names;
}

std::string SafetyLayerRegistry::NamesText() const {
  const std::vector<std::string> names = Names();
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    text += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  }
  return text;
}

void RegisterSafetyFilter(SafetyLayerRegistry::Entry entry) { SafetyLayerRegistry::Global().Add(std::move(entry)); }

void RegisterSafetyFilter(
    std::string name, std::string summary, std::vector<SafetyFilterSetting> settings, SafetyContract contract,
    std::function<std::shared_ptr<const SafetyFilter>(const DockingScenario&, const SafetyFilterValues&)> make) {
  SafetyLayerRegistry::Global().AddSafetyFilter(std::move(name), std::move(summary), std::move(settings),
                                                std::move(contract), std::move(make));
}

std::optional<SafetyFilterChoiceProblem> SafetyFilterChoiceError(const SafetyFilterChoice& choice) {
  const SafetyLayerRegistry& registry = SafetyLayerRegistry::Global();
  const SafetyLayerRegistry::Entry* entry = registry.Find(choice.kind);
  if (entry == nullptr) {
    return SafetyFilterChoiceProblem{"safety_filter.kind", "safety_filter.kind = '" + choice.kind +
                                                               "' is not a registered safety filter, expected " +
                                                               registry.NamesText()};
  }
  for (const auto& [key, value] : choice.settings) {
    const auto it = std::find_if(entry->settings.begin(), entry->settings.end(),
                                 [&key = key](const SafetyFilterSetting& s) { return s.key == key; });
    const std::string path = "safety_filter." + key;
    if (it == entry->settings.end()) {
      std::string allowed;
      for (const SafetyFilterSetting& s : entry->settings) allowed += (allowed.empty() ? "" : ", ") + s.key;
      return SafetyFilterChoiceProblem{path, path + " is not a setting of the safety filter '" + entry->name +
                                                 "', expected " + (allowed.empty() ? "none (it has none)" : allowed)};
    }
    if (!it->Contains(value)) {
      return SafetyFilterChoiceProblem{
          path, path + " = " + FormatDouble(value) + " is out of range, expected " + it->RangeText()};
    }
  }
  return std::nullopt;
}

SafetyFilterValues ResolveSafetyFilterSettings(const SafetyFilterChoice& choice) {
  if (const auto problem = SafetyFilterChoiceError(choice)) throw std::invalid_argument(problem->message);
  return SafetyFilterValues(SafetyLayerRegistry::Global().Get(choice.kind).settings, choice.settings);
}

std::optional<SafetyContract> RegisteredContract(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, SafetyContract> cache;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = cache.find(name); it != cache.end()) return it->second;
  }
  if (SafetyLayerRegistry::Global().Find(name) == nullptr) return std::nullopt;
  DockingScenario scenario;
  scenario.safety_filter = SafetyFilterChoice(name);
  const SafetyContract contract = MakeSafetyLayer(scenario)->contract();
  const std::lock_guard<std::mutex> lock(mutex);
  cache.emplace(name, contract);
  return contract;
}

std::unique_ptr<SafetyLayer> MakeSafetyLayer(const DockingScenario& scenario) {
  const SafetyFilterValues values = ResolveSafetyFilterSettings(scenario.safety_filter);
  const SafetyLayerRegistry::Entry& entry = SafetyLayerRegistry::Global().Get(scenario.safety_filter.kind);
  std::unique_ptr<SafetyLayer> layer = entry.make(scenario, values);
  if (!layer) throw std::invalid_argument("safety filter '" + entry.name + "': its factory returned no layer");
  return layer;
}

}  // namespace safedock
