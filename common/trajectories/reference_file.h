#pragma once
/// @file
/// Planned reference files: the YAML form of a QuinticSpline reference y_ref(t) in R^9.

#include <memory>
#include <string>

#include "safedock/common/trajectories/quintic_spline.h"

namespace safedock {

/// The format tag a planned reference file starts with (key `format`).
inline constexpr const char* kReferenceFileFormat = "safedock-reference-1";

/// Reads a planned reference from YAML text (as written by `safedock plan`):
///
///     format: safedock-reference-1
///     spline:
///       type: quintic-hermite       # C2 piecewise quintic, see QuinticSpline
///       names: [x, y, z, phi, theta, psi, theta1, psi1, theta2]
///       knots: [t0, t1, ...]        # s, strictly increasing
///       values: [[9 numbers], ...]              # y at each knot (m, rad)
///       first_derivatives: [[9 numbers], ...]   # m/s, rad/s
///       second_derivatives: [[9 numbers], ...]  # m/s^2, rad/s^2
///     certificate: {...}            # optional, informational (TubeCertificate)
///     plan: {...}                   # optional, informational (how it was planned)
///
/// Other top-level keys are errors. Throws std::invalid_argument "source:line: ..."
/// naming the key (and element) for a YAML syntax error, a missing, unknown or
/// repeated key (at any depth, the informational blocks' too),
/// a wrong type, a row of the wrong length, a non-finite number or knots that do not
/// increase. `source` names the text in messages (a file name).
std::shared_ptr<const QuinticSpline> ParseReferenceFile(const std::string& yaml,
                                                        const std::string& source = "<reference>");

/// Reads a planned reference file (as ParseReferenceFile); a missing or unreadable
/// file throws std::invalid_argument with the path.
std::shared_ptr<const QuinticSpline> LoadReferenceFile(const std::string& path);

/// The `format:` line and the `spline:` block of a reference file for `spline`
/// (9 elements), with every number in round-trip precision; a writer may append
/// `certificate:` and `plan:` blocks. Throws std::invalid_argument if the spline
/// does not have 9 elements.
std::string ReferenceFileYaml(const QuinticSpline& spline);

}  // namespace safedock
