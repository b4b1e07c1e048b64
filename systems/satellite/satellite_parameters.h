#pragma once

/// @file
/// Physical parameters of the free-floating satellite with a two-link arm
/// (seed paper's Table 1). SI units throughout.

#include <Eigen/Core>

namespace safedock {

/// Geometry and mass properties of the satellite plant. The body is a solid box
/// centred on its centre of mass; the two links are solid cylinders whose axes
/// are their local x axes (see docs/model.md). Plain aggregate: copyable,
/// thread-safe to read.
struct SatelliteParameters {
  /// Mass of the body (solid box) [kg].
  double body_mass = 300.0;
  /// Edge length of the body box along the body frame's x axis [m].
  double body_length = 1.0;
  /// Edge length of the body box along the body frame's y axis [m].
  double body_width = 0.5;
  /// Edge length of the body box along the body frame's z axis [m].
  double body_height = 0.5;
  /// Mass of link 1 (solid cylinder, shoulder to elbow) [kg].
  double link1_mass = 1.0;
  /// Mass of link 2 (solid cylinder, elbow to gripper tip) [kg].
  double link2_mass = 1.0;
  /// Radius of both link cylinders (also the links' capsule radius) [m].
  double link_radius = 0.1;
  /// Length of link 1 along its axis [m].
  double link1_length = 1.0;
  /// Length of link 2 along its axis [m].
  double link2_length = 1.0;
  /// Shoulder joint point S relative to the body centre of mass, in the body
  /// frame B [m] (default: on the top face, 0.4 m forward of the centre).
  Eigen::Vector3d shoulder = Eigen::Vector3d(0.4, 0.0, 0.25);

  /// Checks the parameters. Throws std::invalid_argument naming the offending
  /// field and its value if a mass, length or the radius is not positive, or if
  /// any value (including a shoulder component) is not finite.
  void Validate() const;
};

}  // namespace safedock
