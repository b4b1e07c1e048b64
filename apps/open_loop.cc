#include "open_loop.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "exit_codes.h"
#include "safedock/common/atomic_file.h"
#include "safedock/common/csv.h"
#include "safedock/common/format.h"
#include "safedock/systems/satellite/satellite_plant.h"

namespace safedock::apps {

namespace {

std::vector<std::string> StateNames() {
  return {SatellitePlant::StateNames().begin(), SatellitePlant::StateNames().end()};
}

std::vector<std::string> InputNames() {
  return {SatellitePlant::InputNames().begin(), SatellitePlant::InputNames().end()};
}

std::string StateNameList() {
  std::string s;
  for (const auto& n : SatellitePlant::StateNames()) s += (s.empty() ? "" : ",") + n;
  return s;
}

}  // namespace

InputSchedule ReadSatelliteInputSchedule(const std::string& path) { return ReadInputSchedule(path, InputNames()); }

std::string SatelliteTrajectoryCsv(const std::vector<OpenLoopRow>& rows) {
  return OpenLoopCsv(rows, StateNames(), InputNames());
}

Eigen::VectorXd ParseInitialState(const std::string& spec) {
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(18);
  if (spec.empty()) return x0;
  std::vector<double> values;
  if (std::filesystem::exists(spec) || spec.find(".csv") != std::string::npos) {
    const NumericCsv csv = ReadNumericCsv(spec, StateNames());
    if (csv.rows.size() != 1) {
      throw std::runtime_error(spec + ": has " + std::to_string(csv.rows.size()) +
                               " data rows, expected exactly one initial state");
    }
    values = csv.rows[0];
  } else {
    std::istringstream in(spec);
    std::string cell;
    int index = 0;
    while (std::getline(in, cell, ',')) {
      ++index;
      const auto b = cell.find_first_not_of(' ');
      const auto e = cell.find_last_not_of(' ');
      cell = b == std::string::npos ? "" : cell.substr(b, e - b + 1);
      double v = 0.0;
      auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (cell.empty() || ec != std::errc() || ptr != cell.data() + cell.size() || !std::isfinite(v)) {
        throw UsageError("--initial-state: value " + std::to_string(index) + " is '" + cell +
                                 "', expected a finite number");
      }
      values.push_back(v);
    }
    if (values.size() != 18) {
      throw UsageError("--initial-state: got " + std::to_string(values.size()) +
                               " values, expected 18 (" + StateNameList() + ")");
    }
  }
  x0 = Eigen::Map<const Eigen::VectorXd>(values.data(), 18);
  return x0;
}

int RunOpenLoop(const OpenLoopOptions& options) {
  if (!(options.t_final <= kMaxOpenLoopTFinal)) {  // inf would never end
    throw UsageError("--t-final " + FormatForMessage(options.t_final) + " is out of range, expected at most " +
                     FormatForMessage(kMaxOpenLoopTFinal) + " s");
  }
  const Eigen::VectorXd x0 = ParseInitialState(options.initial_state);  // options: checked before the files
  const InputSchedule schedule = ReadSatelliteInputSchedule(options.input_csv);
  if (!(options.t_final > schedule.t.back())) {
    throw UsageError("--t-final " + FormatForMessage(options.t_final) + " must be after the last input time " +
                     FormatForMessage(schedule.t.back()) + " of " + options.input_csv);
  }
  SimulatorConfig config;
  config.integrator = ParseIntegratorScheme(options.integrator);
  config.rtol = options.rtol;
  config.atol = options.atol;
  const SatellitePlant plant;
  const std::vector<OpenLoopRow> rows = SimulateOpenLoop(plant, schedule, x0, options.t_final, config);
  WriteFileAtomically(options.out_csv, SatelliteTrajectoryCsv(rows));
  std::cout << "wrote " << rows.size() << " rows to " << options.out_csv << "\n";
  return 0;
}

}  // namespace safedock::apps
