#include "safedock/diagrams/open_loop.h"

#include <sstream>
#include <stdexcept>

#include "safedock/common/csv.h"
#include "safedock/common/format.h"
#include "safedock/diagrams/simulator.h"

namespace safedock {

InputSchedule ReadInputSchedule(const std::string& path, const std::vector<std::string>& input_names) {
  std::vector<std::string> header{"t"};
  header.insert(header.end(), input_names.begin(), input_names.end());
  const NumericCsv csv = ReadNumericCsv(path, header);
  if (csv.rows.empty()) throw std::runtime_error(path + ":2: no input rows, expected at least one after the header");
  InputSchedule schedule;
  const auto inputs = static_cast<Eigen::Index>(input_names.size());
  for (size_t i = 0; i < csv.rows.size(); ++i) {
    const double t = csv.rows[i][0];
    if (!schedule.t.empty() && !(t > schedule.t.back())) {
      std::ostringstream msg;
      msg << path << ":" << csv.line_numbers[i] << ": time " << t << " is not after the previous row's time "
          << schedule.t.back() << "; times must increase";
      throw std::runtime_error(msg.str());
    }
    schedule.t.push_back(t);
    schedule.u.push_back(Eigen::Map<const Eigen::VectorXd>(csv.rows[i].data() + 1, inputs));
  }
  return schedule;
}

std::vector<OpenLoopRow> SimulateOpenLoop(const System& system, const InputSchedule& schedule,
                                          const Eigen::VectorXd& x0, double t_final, const SimulatorConfig& config) {
  if (schedule.t.empty()) throw std::invalid_argument("SimulateOpenLoop: the input schedule is empty");
  if (!(t_final > schedule.t.back())) {
    throw std::invalid_argument("SimulateOpenLoop: t_final = " + FormatForMessage(t_final) +
                                " must be after the last input time " + FormatForMessage(schedule.t.back()));
  }
  Simulator sim(system, nullptr, config);
  Context& context = sim.get_mutable_context();
  context.SetTime(schedule.t.front());
  context.SetContinuousState(x0);
  std::vector<OpenLoopRow> rows;
  rows.reserve(schedule.t.size() + 1);
  for (size_t k = 0; k < schedule.t.size(); ++k) {
    system.get_input_port(0).FixValue(&context, schedule.u[k]);
    rows.push_back({schedule.t[k], sim.get_context().get_continuous_state_vector(), schedule.u[k]});
    sim.AdvanceTo(k + 1 < schedule.t.size() ? schedule.t[k + 1] : t_final);
  }
  rows.push_back({t_final, sim.get_context().get_continuous_state_vector(), schedule.u.back()});
  return rows;
}

std::string OpenLoopCsv(const std::vector<OpenLoopRow>& rows, const std::vector<std::string>& state_names,
                        const std::vector<std::string>& input_names) {
  std::string out = "t";
  for (const auto& n : state_names) out += "," + n;
  for (const auto& n : input_names) out += "," + n;
  out += "\n";
  for (const OpenLoopRow& r : rows) {
    out += FormatDouble(r.t);
    for (Eigen::Index i = 0; i < r.state.size(); ++i) out += "," + FormatDouble(r.state[i]);
    for (Eigen::Index i = 0; i < r.u.size(); ++i) out += "," + FormatDouble(r.u[i]);
    out += "\n";
  }
  return out;
}

}  // namespace safedock
