#include "learning_commands.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "gnuplot.h"
#include "safedock/common/atomic_file.h"
#include "safedock/common/csv.h"
#include "safedock/learning/docking/docking_training.h"
#include "safedock/learning/env/vector_environment.h"
#include "safedock/learning/envs/docking_environment.h"
#include "safedock/learning/envs/pendulum_environment.h"
#include "safedock/learning/rl/actor_critic.h"
#include "safedock/learning/rl/checkpoint.h"
#include "safedock/learning/rl/ppo_trainer.h"

namespace safedock::apps {

namespace {

namespace fs = std::filesystem;
using rl::DockingTrainingConfig;

void Print(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

void ApplyFunnel(const std::string& funnel, DockingScenario* scenario) {
  if (funnel == "on") scenario->funnel_enabled = true;
  else if (funnel == "off") scenario->funnel_enabled = false;
  else if (!funnel.empty()) throw std::invalid_argument("--funnel is '" + funnel + "', expected on or off");
}

DockingTrainingConfig ConfigFrom(const TrainOptions& o) {
  DockingTrainingConfig c = o.config.empty() ? DockingTrainingConfig() : rl::LoadDockingTrainingConfig(o.config);
  ApplyFunnel(o.funnel, &c.scenario);
  if (o.iterations) c.iterations = *o.iterations;
  if (o.seed) c.ppo.seed = *o.seed;
  rl::ValidateDockingTrainingConfig(c);
  return c;
}

// The reason a run does not start, before anything is written.
void CheckThreads(int threads) {
  if (threads < 1) throw std::invalid_argument("--threads must be >= 1, got " + std::to_string(threads));
}

int TrainOne(const DockingTrainingConfig& config, const std::string& out_dir, const std::string& resume, int threads,
             const std::string& label) {
  rl::DockingTrainingRun run(config, out_dir, threads);
  if (!resume.empty()) {
    run.Resume(resume);
    Print(label + "resuming " + resume + " at iteration " + std::to_string(run.trainer().iteration()));
  }
  Print(label + "training " + std::to_string(config.iterations) + " iterations of " +
        std::to_string(config.num_environments * config.steps_per_environment) + " steps, funnel " +
        (config.scenario.funnel_enabled ? "on" : "off") + ", seed " + std::to_string(config.ppo.seed) + ", " +
        std::to_string(threads) + " thread(s), into " + out_dir);
  run.Run([&](const std::string& line) { Print(label + line); });
  return 0;
}

// Reads a CSV written by DockingTrainingRun (header + numeric rows).
NumericCsv ReadTable(const std::string& path) { return ReadNumericCsv(path); }

int ColumnOf(const NumericCsv& t, const std::string& name, const std::string& path) {
  const auto it = std::find(t.header.begin(), t.header.end(), name);
  if (it == t.header.end()) throw std::runtime_error(path + ": no column '" + name + "'");
  return static_cast<int>(it - t.header.begin());
}

std::string Fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

int RunTrain(const TrainOptions& options) {
  CheckThreads(options.threads);
  return TrainOne(ConfigFrom(options), options.out_dir, options.resume, options.threads, "");
}

int RunEvaluate(const EvaluateOptions& options) {
  CheckThreads(options.threads);
  if (options.policy.empty()) throw std::invalid_argument("--policy CHECKPOINT is required");
  if (options.episodes < 1) throw std::invalid_argument("--episodes must be >= 1");
  const rl::Checkpoint checkpoint = rl::Checkpoint::Load(options.policy);
  checkpoint.RequireKind("safedock-docking-training");
  const DockingTrainingConfig config =
      rl::ParseDockingTrainingConfig(checkpoint.Get("config"), options.policy + " [config]", "");
  DockingScenario scenario = ParseDockingScenario(checkpoint.Get("scenario"), options.policy + " [scenario]");
  ApplyFunnel(options.funnel, &scenario);
  if (scenario.log_period <= 0.0) scenario.log_period = 0.1;
  std::istringstream model_text(checkpoint.Get("model"));
  rl::ActorCritic model = rl::ActorCritic::Read(model_text);
  auto task = rl::DockingTask::Make(scenario, config.observation, config.exit_test);
  rl::VectorEnvironment envs([&](int) { return std::make_unique<rl::DockingEnvironment>(task); },
                             std::min(options.episodes, 10), options.threads);
  if (envs.observation_size() != model.observation_size()) {
    throw std::runtime_error(options.policy + ": the policy observes " + std::to_string(model.observation_size()) +
                             " values, the task gives " + std::to_string(envs.observation_size()));
  }
  fs::create_directories(options.out_dir);
  Print("evaluating " + options.policy + " for " + std::to_string(options.episodes) + " episodes, funnel " +
        (scenario.funnel_enabled ? "on" : "off"));
  const auto records = rl::RunEpisodes(model, envs, options.episodes, 0, true, [&](int e, const rl::Environment& env) {
    char name[64];
    std::snprintf(name, sizeof name, "/episode_%03d.csv", e);
    WriteFileAtomically(options.out_dir + name, static_cast<const rl::DockingEnvironment&>(env).GetLogCsv());
  });
  std::ostringstream json;
  json.precision(10);
  int violations = 0;
  double interventions = 0.0, ret = 0.0, peak = 0.0;
  json << "{\n  \"policy\": \"" << options.policy << "\", \"funnel\": " << (scenario.funnel_enabled ? "true" : "false")
       << ", \"trained_iterations\": ";
  {
    std::istringstream learner(checkpoint.Get("learner"));
    std::string word;
    int iteration = 0;
    while (learner >> word) {
      if (word == "iteration") learner >> iteration;
    }
    json << iteration;
  }
  json << ",\n  \"episodes\": [\n";
  for (std::size_t k = 0; k < records.size(); ++k) {
    const auto& r = records[k];
    json << "    {\"seed\": " << r.seed << ", \"return\": " << r.episode_return << ", \"length\": " << r.length;
    for (const auto& [name, value] : r.metrics) {
      json << ", \"" << name << "\": " << value;
      if (name == "violated") violations += value > 0.5;
      if (name == "interventions") interventions += value;
      if (name == "peak_funnel_input") peak = std::max(peak, value);
    }
    ret += r.episode_return;
    json << "}" << (k + 1 < records.size() ? "," : "") << "\n";
  }
  const double n = static_cast<double>(records.size());
  json << "  ],\n  \"aggregate\": {\"episodes\": " << records.size() << ", \"mean_return\": " << ret / n
       << ", \"violations\": " << violations << ", \"interventions\": " << interventions
       << ", \"peak_funnel_input\": " << peak << "}\n}\n";
  WriteFileAtomically(options.out_dir + "/summary.json", json.str());
  Print("mean return " + Fixed(ret / n, 3) + ", " + std::to_string(violations) + " violation(s), " +
        Fixed(interventions, 0) + " intervention(s); results in " + options.out_dir +
        ": episode_NNN.csv summary.json");
  return 0;
}

int RunExperiment(const TrainOptions& options) {
  CheckThreads(options.threads);
  if (!options.resume.empty()) throw std::invalid_argument("experiment does not resume; use train --resume per run");
  DockingTrainingConfig on = ConfigFrom(options);
  on.scenario.funnel_enabled = true;
  DockingTrainingConfig off = on;
  off.scenario.funnel_enabled = false;
  const std::string dir = options.out_dir;
  fs::create_directories(dir);
  const auto start = std::chrono::steady_clock::now();
  TrainOne(on, dir + "/funnel_on", "", options.threads, "[funnel on]  ");
  TrainOne(off, dir + "/funnel_off", "", options.threads, "[funnel off] ");
  const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 60.0;

  // The data.
  const std::string on_progress = dir + "/funnel_on/progress.csv", off_progress = dir + "/funnel_off/progress.csv";
  const std::string on_eval = dir + "/funnel_on/evaluation.csv", off_eval = dir + "/funnel_off/evaluation.csv";
  const NumericCsv pon = ReadTable(on_progress), poff = ReadTable(off_progress);
  const NumericCsv eon = ReadTable(on_eval), eoff = ReadTable(off_eval);
  const int ret = ColumnOf(pon, "mean_return", on_progress);
  const int viol = ColumnOf(pon, "violations", on_progress);
  const int peak = ColumnOf(pon, "peak_funnel_input", on_progress);
  const int eviol = ColumnOf(eon, "violations", on_eval);
  const int eint = ColumnOf(eon, "interventions", on_eval);
  const int eit = ColumnOf(eon, "iteration", on_eval);
  const std::size_t iters = std::min(pon.rows.size(), poff.rows.size());

  // The seed's claims, checked on this run.
  int on_violations = 0;
  for (const auto& r : pon.rows) on_violations += static_cast<int>(r[viol]);
  for (const auto& r : eon.rows) on_violations += static_cast<int>(r[eviol]);
  int above = 0;
  double tail_on = 0.0, tail_off = 0.0;
  const std::size_t tail = std::max<std::size_t>(1, iters / 10);
  for (std::size_t i = 0; i < iters; ++i) {
    if (pon.rows[i][ret] > poff.rows[i][ret]) ++above;
    if (i + tail >= iters) {
      tail_on += pon.rows[i][ret] / static_cast<double>(tail);
      tail_off += poff.rows[i][ret] / static_cast<double>(tail);
    }
  }
  const double first_off_viol = eoff.rows.front()[eviol], last_off_viol = eoff.rows.back()[eviol];
  const double first_int = eon.rows.front()[eint], last_int = eon.rows.back()[eint];
  auto verdict = [](bool ok) { return ok ? std::string("**holds**") : std::string("**does not hold**"); };

  // Figures.
  const std::string common = "set datafile separator ','\nset grid\nset key top left\n";
  RunGnuplot("set terminal pngcairo size 1000,550\nset output " + GnuplotQuote(dir + "/fig2b_return.png") + "\n" +
                 common + "set xlabel 'iteration'\nset ylabel 'mean episode return'\n"
                 "set title 'Return per iteration (training episodes)'\nplot " +
                 GnuplotQuote(on_progress) + " using 1:" + std::to_string(ret + 1) +
                 " with lines lw 2 title 'with funnel', " + GnuplotQuote(off_progress) + " using 1:" +
                 std::to_string(ret + 1) + " with lines lw 2 title 'without funnel'\n",
             "Fig. 2b");
  RunGnuplot("set terminal pngcairo size 1000,550\nset output " + GnuplotQuote(dir + "/fig3a_violations.png") + "\n" +
                 common + "set xlabel 'iteration'\nset ylabel 'episodes leaving the funnel (of " +
                 std::to_string(on.evaluation_episodes) + ")'\nset yrange [0:*]\n"
                 "set title 'Funnel violations without the funnel controller'\nplot " +
                 GnuplotQuote(off_eval) + " using 1:" + std::to_string(eviol + 1) +
                 " with linespoints lw 2 pt 7 title 'without funnel', " + GnuplotQuote(on_eval) + " using 1:" +
                 std::to_string(eviol + 1) + " with linespoints lw 2 pt 5 title 'with funnel'\n",
             "Fig. 3a");
  RunGnuplot("set terminal pngcairo size 1000,550\nset output " + GnuplotQuote(dir + "/fig3b_interventions.png") +
                 "\n" + common + "set xlabel 'iteration'\nset ylabel 'interventions in " +
                 std::to_string(on.evaluation_episodes) + " episodes'\nset yrange [0:*]\n"
                 "set title 'Funnel controller interventions'\nplot " +
                 GnuplotQuote(on_eval) + " using 1:" + std::to_string(eint + 1) +
                 " with linespoints lw 2 pt 7 title 'with funnel'\n",
             "Fig. 3b");
  for (const char* which : {"before", "after"}) {
    const std::string csv = dir + "/funnel_on/psi1_" + which + ".csv";
    std::ifstream in(csv);
    std::string header_line;
    if (!std::getline(in, header_line)) throw std::runtime_error(csv + ": cannot read its header");
    const std::size_t columns = static_cast<std::size_t>(std::count(header_line.begin(), header_line.end(), ',')) + 1;
    std::string plot = "set terminal pngcairo size 1000,550\nset output " +
                       GnuplotQuote(dir + "/fig4" + (std::string(which) == "before" ? "a" : "b") + "_psi1_" + which +
                                    ".png") +
                       "\n" + common + "set key top right\nset xlabel 't [s]'\nset ylabel 'psi1 [rad]'\nset title 'psi1 of " +
                       std::to_string(columns - 3) + " episodes " + which +
                       " training, with the funnel bounds'\nplot " + GnuplotQuote(csv) +
                       " using 1:($2-$3):($2+$3) with filledcurves fc rgb '#dde8f5' title 'funnel'";
    for (std::size_t c = 3; c < columns; ++c) {
      plot += ", '' using 1:" + std::to_string(c + 1) + " with lines lw 1 lc rgb '#c0392b' notitle";
    }
    plot += ", '' using 1:2 with lines lw 2 dt 2 lc rgb '#333333' title 'reference'\n";
    RunGnuplot(plot, std::string("Fig. 4 (") + which + ")");
  }
  RunGnuplot("set terminal pngcairo size 1000,550\nset output " + GnuplotQuote(dir + "/peak_funnel_input.png") + "\n" +
                 common + "set xlabel 'iteration'\nset ylabel 'max |alpha u_funnel|'\nset yrange [0:*]\n"
                 "set title 'Peak funnel controller input per iteration (training episodes)'\nplot " +
                 GnuplotQuote(on_progress) + " using 1:" + std::to_string(peak + 1) +
                 " with lines lw 2 title 'with funnel'\n",
             "peak funnel input");

  std::ostringstream md;
  md << "# safedock experiment: PPO with and without the funnel controller\n\n"
     << "Both runs: the same configuration and seed (" << on.ppo.seed << "), " << on.iterations << " iterations of "
     << on.num_environments * on.steps_per_environment << " steps, observation "
     << (on.observation == DockingObservation::kFull ? "full (state, e, e_dot, t/T)" : "seed (state)")
     << ", evaluations of " << on.evaluation_episodes << " stochastic episodes every " << on.evaluate_every
     << " iterations. Wall time " << Fixed(minutes, 1) << " min with " << options.threads << " thread(s).\n"
     << "Configuration: `funnel_on/config.yaml`; data: `funnel_on/`, `funnel_off/` (progress.csv, evaluation.csv, "
        "psi1_before.csv, psi1_after.csv, checkpoints/).\n\n"
     << "## The seed's claims in this run\n\n"
     << "| claim | result | verdict |\n|---|---|---|\n"
     << "| zero violations with the funnel at every iteration | " << on_violations
     << " violating episodes (training and evaluation) | " << verdict(on_violations == 0) << " |\n"
     << "| the funnel run's return is above the other's | above at " << above << " of " << iters
     << " iterations; last " << tail << " iterations: " << Fixed(tail_on, 3) << " vs " << Fixed(tail_off, 3) << " | "
     << verdict(tail_on > tail_off && above * 2 > static_cast<int>(iters)) << " |\n"
     << "| violations without the funnel fall to zero | " << first_off_viol << " of " << on.evaluation_episodes
     << " before training, " << last_off_viol << " after | " << verdict(last_off_viol == 0 && first_off_viol > 0)
     << " |\n"
     << "| funnel interventions fall | " << first_int << " before training, " << last_int << " after | "
     << verdict(last_int < first_int) << " |\n\n"
     << "## Figures\n\n"
     << "Return per iteration (seed's Fig. 2b; data: `funnel_*/progress.csv`, column mean_return):\n\n"
     << "![return](fig2b_return.png)\n\n"
     << "Violations in " << on.evaluation_episodes
     << " evaluation episodes without the funnel (seed's Fig. 3a; `funnel_*/evaluation.csv`):\n\n"
     << "![violations](fig3a_violations.png)\n\n"
     << "Funnel interventions in " << on.evaluation_episodes
     << " evaluation episodes with it (seed's Fig. 3b; `funnel_on/evaluation.csv`):\n\n"
     << "![interventions](fig3b_interventions.png)\n\n"
     << "psi1 of the evaluation episodes with the funnel bounds, before and after training (seed's Figs. 4a, 4b; "
        "`funnel_on/psi1_*.csv`):\n\n"
     << "![before](fig4a_psi1_before.png)\n\n![after](fig4b_psi1_after.png)\n\n"
     << "Peak funnel input per iteration (not in the seed; `funnel_on/progress.csv`, column peak_funnel_input):\n\n"
     << "![peak](peak_funnel_input.png)\n\n"
     << "## Evaluations\n\n| iteration | with funnel: return | violations | interventions | without: return | "
        "violations |\n|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < std::min(eon.rows.size(), eoff.rows.size()); ++i) {
    md << "| " << eon.rows[i][eit] << " | " << Fixed(eon.rows[i][2], 3) << " | " << eon.rows[i][eviol] << " | "
       << eon.rows[i][eint] << " | " << Fixed(eoff.rows[i][2], 3) << " | " << eoff.rows[i][eviol] << " |\n";
  }
  WriteFileAtomically(dir + "/report.md", md.str());
  Print("report: " + dir + "/report.md");
  return 0;
}

int RunValidatePendulum(const std::string& out_dir, std::uint64_t seed, long steps, int threads) {
  CheckThreads(threads);
  if (steps < 4096) throw std::invalid_argument("--steps must be >= 4096 (one iteration), got " + std::to_string(steps));
  const rl::PpoTrainerConfig c = rl::ZooPendulumConfig(seed);
  auto diagram = rl::PendulumEnvironment::MakeDiagram();
  auto factory = [&](int) { return std::make_unique<rl::PendulumEnvironment>(diagram); };
  rl::VectorEnvironment envs(factory, 4, threads);
  rl::VectorRolloutCollector collector(envs, 1024, seed);
  rl::PpoTrainer trainer(c, 3, 1);
  trainer.updater().set_num_threads(threads);
  rl::VectorEnvironment eval_envs(factory, 10, threads);
  fs::create_directories(out_dir);
  std::string csv = "iteration,steps,train_return,eval_return_mean,eval_return_std\n";
  const int iterations = static_cast<int>((steps + 4095) / 4096);
  auto evaluate = [&](double* mean, double* sd) {
    const auto eps = rl::RunEpisodes(trainer.model(), eval_envs, 100, seed + 1000, false);
    double s = 0, s2 = 0;
    for (const auto& e : eps) s += e.episode_return;
    *mean = s / 100.0;
    for (const auto& e : eps) s2 += (e.episode_return - *mean) * (e.episode_return - *mean);
    *sd = std::sqrt(s2 / 100.0);
  };
  double mean = 0, sd = 0;
  evaluate(&mean, &sd);
  csv += "0,0,nan," + FormatDouble(mean) + "," + FormatDouble(sd) + "\n";
  Print("Pendulum-v1 validation: " + std::to_string(iterations) + " iterations of 4096 steps; before training: " +
        Fixed(mean, 1) + " +- " + Fixed(sd, 1));
  const auto start = std::chrono::steady_clock::now();
  for (int k = 1; k <= iterations; ++k) {
    const rl::IterationStats s = trainer.RunIteration(collector);
    const bool eval = k % 5 == 0 || k == iterations;
    if (eval) evaluate(&mean, &sd);
    csv += std::to_string(k) + "," + std::to_string(s.total_samples) + "," + FormatDouble(s.mean_return) + "," +
           (eval ? FormatDouble(mean) + "," + FormatDouble(sd) : std::string("nan,nan")) + "\n";
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    Print("iteration " + std::to_string(k) + "/" + std::to_string(iterations) + "  steps " +
          std::to_string(s.total_samples) + "  return " + Fixed(s.mean_return, 1) +
          (eval ? "  greedy eval " + Fixed(mean, 1) + " +- " + Fixed(sd, 1) : std::string()) + "  KL " +
          Fixed(s.update.final_kl, 4) + "  " + Fixed(s.total_samples / elapsed, 0) + " steps/s");
  }
  WriteFileAtomically(out_dir + "/pendulum_curve.csv", csv);
  RunGnuplot("set terminal pngcairo size 900,500\nset output " + GnuplotQuote(out_dir + "/pendulum_curve.png") +
                 "\nset datafile separator ','\nset grid\nset key bottom right\nset xlabel 'environment steps'\n"
                 "set ylabel 'episode return'\nset title 'PPO on Pendulum-v1 (published: -172 +- 104 at 100k steps)'\n"
                 "plot " + GnuplotQuote(out_dir + "/pendulum_curve.csv") +
                 " using 2:3 with lines lw 2 title 'training episodes', '' using 2:4:5 with yerrorbars pt 7 "
                 "title 'greedy evaluation (100 episodes, mean +- sd)', -172 with lines dt 2 lw 2 title "
                 "'rl-baselines3-zoo PPO'\n",
             "the Pendulum curve");
  const bool within = std::abs(mean - (-172.0)) <= 104.0;
  Print("after " + std::to_string(trainer.total_samples()) + " steps: " + Fixed(mean, 1) + " +- " + Fixed(sd, 1) +
        " over 100 greedy episodes; rl-baselines3-zoo: -172 +- 104 -> " +
        (within ? "within the published spread" : "OUTSIDE the published spread"));
  Print("results in " + out_dir + ": pendulum_curve.csv pendulum_curve.png");
  return within ? 0 : 3;
}

}  // namespace safedock::apps
