#pragma once
/// @file
/// RunGnuplot: draws figures (PNG files) by running the gnuplot program; the
/// command's and any other room's figures (e.g. the Python module's) go through it.

#include <string>

namespace safedock {

/// Runs gnuplot on `script` (which sets its own terminal and output). Throws
/// std::runtime_error with gnuplot's messages if it is missing or fails, or if a PNG
/// the script's "set output" lines name is not whole afterwards (gnuplot exits 0 on a
/// full disk); `what` names the figure in the message.
void RunGnuplot(const std::string& script, const std::string& what);

/// Quotes `text` for a gnuplot string literal.
std::string GnuplotQuote(const std::string& text);

}  // namespace safedock
