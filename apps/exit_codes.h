#pragma once
/// @file
/// The exit codes of every command of `safedock`, usage errors and negative results.

#include <stdexcept>
#include <string>

namespace safedock::apps {

/// The exit codes of every command (README.md, "Exit codes").
enum ExitCode : int {
  kExitSuccess = 0,  ///< the command did what it was asked
  kExitError = 1,    ///< an error: a file that cannot be read or written, a run that failed
  kExitUsage = 2,    ///< a usage error: an unknown option, a bad option value, options that contradict
  kExitNegative = 3  ///< a negative result: not certified, a guaranteed class broken, a check or bound missed
};

/// A bad option value or combination of options: the command exits with kExitUsage.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Runs `body` and returns what it returns; a std::invalid_argument it throws comes out
/// as a UsageError with the same message (for checks of options made by library code).
template <typename Body>
auto AsUsageError(Body&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const UsageError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

/// Says a negative result on stderr ("safedock: <message>") and returns kExitNegative.
int NegativeResult(const std::string& message);
/// Prints a warning on stderr ("safedock: warning: <message>").
void Warn(const std::string& message);

}  // namespace safedock::apps
