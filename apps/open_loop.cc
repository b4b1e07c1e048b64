#include "open_loop.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "safedock/common/atomic_file.h"
#include "safedock/common/csv.h"
#include "safedock/common/format.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/systems/satellite/satellite_plant.h"

namespace safedock::apps {

namespace {

std::vector<std::string> InputHeader() {
  std::vector<std::string> h{"t"};
  for (const auto& n : SatellitePlant::InputNames()) h.push_back(n);
  return h;
}

std::string StateNameList() {
  std::string s;
  for (const auto& n : SatellitePlant::StateNames()) s += (s.empty() ? "" : ",") + n;
  return s;
}

}  // namespace

InputSchedule ReadInputSchedule(const std::string& path) {
  const NumericCsv csv = ReadNumericCsv(path, InputHeader());
  if (csv.rows.empty()) throw std::runtime_error(path + ":2: no input rows, expected at least one after the header");
  InputSchedule schedule;
  for (size_t i = 0; i < csv.rows.size(); ++i) {
    const double t = csv.rows[i][0];
    if (!schedule.t.empty() && !(t > schedule.t.back())) {
      std::ostringstream msg;
      msg << path << ":" << csv.line_numbers[i] << ": time " << t << " is not after the previous row's time "
          << schedule.t.back() << "; times must increase";
      throw std::runtime_error(msg.str());
    }
    schedule.t.push_back(t);
    schedule.u.push_back(Eigen::Map<const Vector9d>(csv.rows[i].data() + 1));
  }
  return schedule;
}

Eigen::Matrix<double, 18, 1> ParseInitialState(const std::string& spec) {
  Eigen::Matrix<double, 18, 1> x0 = Eigen::Matrix<double, 18, 1>::Zero();
  if (spec.empty()) return x0;
  std::vector<double> values;
  if (std::filesystem::exists(spec) || spec.find(".csv") != std::string::npos) {
    std::vector<std::string> header(SatellitePlant::StateNames().begin(), SatellitePlant::StateNames().end());
    const NumericCsv csv = ReadNumericCsv(spec, header);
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
        throw std::runtime_error("--initial-state: value " + std::to_string(index) + " is '" + cell +
                                 "', expected a finite number");
      }
      values.push_back(v);
    }
    if (values.size() != 18) {
      throw std::runtime_error("--initial-state: got " + std::to_string(values.size()) +
                               " values, expected 18 (" + StateNameList() + ")");
    }
  }
  x0 = Eigen::Map<const Eigen::Matrix<double, 18, 1>>(values.data());
  return x0;
}

std::vector<TrajectoryRow> SimulateOpenLoop(const SatelliteParameters& parameters, const InputSchedule& schedule,
                                            const Eigen::Matrix<double, 18, 1>& x0, double t_final,
                                            const SimulatorConfig& config) {
  if (schedule.t.empty()) throw std::invalid_argument("SimulateOpenLoop: the input schedule is empty");
  if (!(t_final > schedule.t.back())) {
    std::ostringstream msg;
    msg << "--t-final " << t_final << " must be after the last input time " << schedule.t.back();
    throw std::invalid_argument(msg.str());
  }
  if (!(t_final <= kMaxOpenLoopTFinal)) {  // inf would never end
    throw std::invalid_argument("--t-final " + FormatForMessage(t_final) + " is out of range, expected at most " +
                                FormatForMessage(kMaxOpenLoopTFinal) + " s");
  }
  SatellitePlant plant(parameters);
  Simulator sim(plant, nullptr, config);
  Context& context = sim.get_mutable_context();
  context.SetTime(schedule.t.front());
  context.SetContinuousState(x0);
  std::vector<TrajectoryRow> rows;
  rows.reserve(schedule.t.size() + 1);
  for (size_t k = 0; k < schedule.t.size(); ++k) {
    plant.get_input_port(0).FixValue(&context, schedule.u[k]);
    rows.push_back({schedule.t[k], sim.get_context().get_continuous_state_vector(), schedule.u[k]});
    sim.AdvanceTo(k + 1 < schedule.t.size() ? schedule.t[k + 1] : t_final);
  }
  rows.push_back({t_final, sim.get_context().get_continuous_state_vector(), schedule.u.back()});
  return rows;
}

std::string TrajectoryCsv(const std::vector<TrajectoryRow>& rows) {
  std::string out = "t";
  for (const auto& n : SatellitePlant::StateNames()) out += "," + n;
  for (const auto& n : SatellitePlant::InputNames()) out += "," + n;
  out += "\n";
  for (const TrajectoryRow& r : rows) {
    out += FormatDouble(r.t);
    for (int i = 0; i < 18; ++i) out += "," + FormatDouble(r.state[i]);
    for (int i = 0; i < 9; ++i) out += "," + FormatDouble(r.u[i]);
    out += "\n";
  }
  return out;
}

int RunOpenLoop(const OpenLoopOptions& options) {
  const InputSchedule schedule = ReadInputSchedule(options.input_csv);
  const Eigen::Matrix<double, 18, 1> x0 = ParseInitialState(options.initial_state);
  SimulatorConfig config;
  config.integrator = ParseIntegratorScheme(options.integrator);
  config.rtol = options.rtol;
  config.atol = options.atol;
  const std::vector<TrajectoryRow> rows = SimulateOpenLoop(SatelliteParameters{}, schedule, x0, options.t_final, config);
  WriteFileAtomically(options.out_csv, TrajectoryCsv(rows));
  std::cout << "wrote " << rows.size() << " rows to " << options.out_csv << "\n";
  return 0;
}

}  // namespace safedock::apps
