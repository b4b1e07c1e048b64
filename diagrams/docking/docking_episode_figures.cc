#include "safedock/diagrams/docking/docking_episode_figures.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "safedock/common/gnuplot_figure.h"
#include "safedock/diagrams/docking/docking_diagram.h"

namespace safedock {

std::string DockingEpisodeCsvName(const std::string& dir, int k) {
  char name[64];
  std::snprintf(name, sizeof name, "/episode_%03d.csv", k);
  return dir + name;
}

namespace {

// 1-based column of `name` in the episode CSV (t, LogColumns(), funnel_radius).
int CsvColumn(const std::string& name) {
  if (name == "t") return 1;
  const auto& c = DockingDiagram::LogColumns();
  const auto it = std::find(c.begin(), c.end(), name);
  if (it != c.end()) return static_cast<int>(it - c.begin()) + 2;
  if (name == "funnel_radius") return static_cast<int>(c.size()) + 2;
  throw std::logic_error("no CSV column " + name);
}

// The arm's tracking in episode 0 with the funnel bounds (the paper's Fig. 5).
void PlotArmTracking(const std::string& dir) {
  const std::string first = GnuplotQuote(DockingEpisodeCsvName(dir, 0));
  std::string arm = "set terminal pngcairo size 1200,900\nset output " + GnuplotQuote(dir + "/arm_tracking.png") +
                    "\nset datafile separator ','\nset multiplot layout 3,1 title 'Arm joints with reference and "
                    "funnel bounds (episode 0)'\nset grid\nset key outside right\n";
  const char* joints[3] = {"theta1", "psi1", "theta2"};
  const std::string rad = std::to_string(CsvColumn("funnel_radius"));
  for (int j = 0; j < 3; ++j) {
    const std::string q = std::to_string(CsvColumn(joints[j]));
    const std::string ref = std::to_string(CsvColumn(std::string(joints[j]) + "_ref"));
    arm += "set ylabel '" + std::string(joints[j]) + " [rad]'\n" + (j == 2 ? "set xlabel 't [s]'\n" : "") + "plot " +
           first + " using 1:(column(" + ref + ")-column(" + rad + ")):(column(" + ref + ")+column(" + rad +
           ")) with filledcurves fc rgb '#dde8f5' title 'funnel', '' using 1:" + ref +
           " with lines lw 2 dt 2 lc rgb '#333333' title 'reference', '' using 1:" + q +
           " with lines lw 2 lc rgb '#c0392b' title '" + joints[j] + "'\n";
  }
  RunGnuplot(arm + "unset multiplot\n", "the arm tracking figure");
}

// |e2| of every episode against the lambda band (the paper's Fig. 2b).
void PlotE2(const std::string& dir, int episodes, double lambda) {
  std::string e2 = "set terminal pngcairo size 1000,500\nset output " + GnuplotQuote(dir + "/e2_norm.png") +
                   "\nset datafile separator ','\nset grid\nset xlabel 't [s]'\nset ylabel '|e2|'\nset yrange [0:1.05]\n"
                   "set title '|e2| of every episode; the funnel acts above lambda = " +
                   std::to_string(lambda).substr(0, 4) + "'\nset object 1 rect from graph 0, first " +
                   std::to_string(lambda) + " to graph 1, first 1 fc rgb '#f5dddd' behind\nplot ";
  for (int k = 0; k < episodes; ++k) {
    e2 += std::string(k ? ", " : "") + GnuplotQuote(DockingEpisodeCsvName(dir, k)) + " using 1:" +
          std::to_string(CsvColumn("e2_norm")) + " with lines lw 1 notitle";
  }
  RunGnuplot(e2 + "\n", "the |e2| figure");
}

}  // namespace

void WriteDockingEpisodeFigures(const std::string& dir, int episodes, double lambda) {
  PlotArmTracking(dir);
  PlotE2(dir, episodes, lambda);
}

}  // namespace safedock
