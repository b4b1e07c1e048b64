#pragma once
/// @file
/// The episode CSVs' names in a results folder and their figures (`safedock simulate`).

#include <string>

namespace safedock {

/// DIR/episode_NNN.csv: the name of episode k's DockingEpisodeCsv in the folder `dir`.
std::string DockingEpisodeCsvName(const std::string& dir, int k);

/// Writes DIR/arm_tracking.png (the arm's joints of episode 0 with their reference and
/// the funnel bounds: the paper's Fig. 5) and DIR/e2_norm.png (|e2| of the `episodes`
/// episodes against the band above `lambda` where the funnel acts: the paper's Fig. 2b)
/// with gnuplot, from the episode CSVs written before. Throws std::runtime_error if
/// gnuplot fails.
void WriteDockingEpisodeFigures(const std::string& dir, int episodes, double lambda);

}  // namespace safedock
