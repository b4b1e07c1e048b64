#include "demo_command.h"

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "open_loop.h"
#include "safedock/common/atomic_file.h"
#include "safedock/common/csv.h"
#include "safedock/common/format.h"
#include "safedock/common/gnuplot_figure.h"
#include "safedock/common/output_folder.h"
#include "safedock/systems/satellite/satellite_plant.h"

namespace safedock::apps {

namespace {

// Rest-to-rest joint acceleration that moves a joint by `delta` in `duration`
// seconds: a(t) = 2 pi delta / T^2 sin(2 pi t / T) on [0, T], zero after.
double RestToRest(double delta, double duration, double t) {
  if (t >= duration) return 0.0;
  return 2.0 * std::numbers::pi * delta / (duration * duration) * std::sin(2.0 * std::numbers::pi * t / duration);
}

// The demo's figures: arm joints, body attitude and momenta, from the CSVs in `dir`.
void PlotDemo(const std::string& dir) {
  const std::string traj = GnuplotQuote(dir + "/trajectory.csv");
  RunGnuplot("set terminal pngcairo size 900,500\nset output " + GnuplotQuote(dir + "/arm_joints.png") +
                 "\nset datafile separator ','\nset key autotitle columnhead\nset grid\n"
                 "set xlabel 't [s]'\nset ylabel 'joint angle [rad]'\nset title 'Arm joints (commanded rest-to-rest)'\n"
                 "plot " + traj + " using 1:8 with lines lw 2, '' using 1:9 with lines lw 2, '' using 1:10 with lines lw 2\n",
             "the arm joint figure");
  RunGnuplot("set terminal pngcairo size 900,500\nset output " + GnuplotQuote(dir + "/body_attitude.png") +
                 "\nset datafile separator ','\nset key autotitle columnhead\nset grid\n"
                 "set xlabel 't [s]'\nset ylabel 'Euler angle [rad]'\n"
                 "set title 'Body attitude: the reaction to the arm (no torque applied)'\n"
                 "plot " + traj + " using 1:5 with lines lw 2, '' using 1:6 with lines lw 2, '' using 1:7 with lines lw 2\n",
             "the body attitude figure");
  RunGnuplot("set terminal pngcairo size 900,500\nset output " + GnuplotQuote(dir + "/momentum.png") +
                 "\nset datafile separator ','\nset grid\nset logscale y\nset format y '%.0e'\n"
                 "set xlabel 't [s]'\nset ylabel '|momentum|'\nset title 'Momenta stay zero (conservation check)'\n"
                 "plot " + GnuplotQuote(dir + "/momentum.csv") +
                 " using 1:(sqrt($2**2+$3**2+$4**2)+1e-18) with lines lw 2 title '|p| [kg m/s]',"
                 " '' using 1:(sqrt($5**2+$6**2+$7**2)+1e-18) with lines lw 2 title '|L| [kg m^2/s]'\n",
             "the momentum figure");
}

}  // namespace

int RunDemo(const DemoOptions& options) {
  OutputFolder out = OutputFolder::Folder(options.out_dir);  // all results or none
  const double t_final = 30.0, dt = 0.02, duration = 20.0;
  const Eigen::Vector3d delta(std::numbers::pi / 4, std::numbers::pi / 2, -std::numbers::pi / 3);
  InputSchedule schedule;
  for (int k = 0; k * dt < t_final - 1e-9; ++k) {
    const double t = k * dt, mid = t + 0.5 * dt;  // hold the mid-interval value
    Eigen::VectorXd u = Eigen::VectorXd::Zero(9);
    for (int j = 0; j < 3; ++j) u[6 + j] = RestToRest(delta[j], duration, mid);
    schedule.t.push_back(t);
    schedule.u.push_back(u);
  }
  SimulatorConfig config;
  config.integrator = ParseIntegratorScheme(options.integrator);
  config.rtol = 1e-10;
  config.atol = 1e-12;
  const auto start = std::chrono::steady_clock::now();
  const SatellitePlant plant;
  const std::vector<OpenLoopRow> rows = SimulateOpenLoop(plant, schedule, Eigen::VectorXd::Zero(18), t_final, config);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const SatelliteDynamics dynamics;
  std::string momentum = "t,px,py,pz,Lx,Ly,Lz,com_x,com_y,com_z,tip_x,tip_y,tip_z\n";
  double max_p = 0.0, max_l = 0.0, max_com = 0.0;
  for (const OpenLoopRow& r : rows) {
    const Vector9d q = r.state.head<9>(), qdot = r.state.tail<9>();
    const Eigen::Vector3d p = dynamics.LinearMomentum(q, qdot), l = dynamics.AngularMomentum(q, qdot);
    const Eigen::Vector3d com = dynamics.CenterOfMass(q), tip = dynamics.TipPosition(q);
    max_p = std::max(max_p, p.norm());
    max_l = std::max(max_l, l.norm());
    max_com = std::max(max_com, (com - dynamics.CenterOfMass(rows.front().state.head<9>())).norm());
    momentum += FormatDouble(r.t);
    for (const Eigen::Vector3d* v : {&p, &l, &com, &tip}) {
      for (int i = 0; i < 3; ++i) momentum += "," + FormatDouble((*v)[i]);
    }
    momentum += "\n";
  }
  const std::string dir = out.path();
  WriteFileAtomically(dir + "/trajectory.csv", SatelliteTrajectoryCsv(rows));
  WriteFileAtomically(dir + "/momentum.csv", momentum);
  const Eigen::VectorXd& last = rows.back().state;
  const nlohmann::ordered_json json = {  // non-finite numbers are written as null
      {"scenario", "arm rest-to-rest manoeuvre, no body force or torque"},
      {"t_final", t_final},
      {"integrator", options.integrator},
      {"wall_time_s", seconds},
      {"final_arm", {last[6], last[7], last[8]}},
      {"final_body_attitude", {last[3], last[4], last[5]}},
      {"max_linear_momentum", max_p},
      {"max_angular_momentum", max_l},
      {"max_center_of_mass_displacement", max_com}};
  WriteFileAtomically(dir + "/summary.json", json.dump(2) + "\n");

  PlotDemo(dir);
  out.Commit();

  std::cout << "demo: arm manoeuvre of " << t_final << " s simulated in " << seconds << " s (" << options.integrator
            << ")\n"
            << "  final body attitude (phi, theta, psi) = (" << last[3] << ", " << last[4] << ", " << last[5]
            << ") rad\n"
            << "  max |p| = " << max_p << " kg m/s, max |L| = " << max_l << " kg m^2/s (both should be ~0)\n"
            << "results in " << out.final_path() << ": trajectory.csv momentum.csv summary.json arm_joints.png body_attitude.png "
               "momentum.png\n";
  return 0;
}

void AddDemoCommand(CommandRegistry& registry) {
  auto options = std::make_shared<DemoOptions>();
  CLI::App* demo = registry.app().add_subcommand(
      "demo", "Run the built-in default scenario (arm manoeuvre of the free-floating satellite)");
  demo->add_option("--out", options->out_dir, "Folder for the results")->capture_default_str()->check(kOutPath);
  demo->add_option("--integrator", options->integrator, "cvode-bdf, cvode-adams, arkode-erk, rk4 or dopri5")
      ->capture_default_str()
      ->check(kIntegrator);
  registry.Add(demo, [options](const MpiSession&) { return RunDemo(*options); });
}

}  // namespace safedock::apps
