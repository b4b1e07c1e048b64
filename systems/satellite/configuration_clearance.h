#pragma once
/// @file
/// ConfigurationClearance: how far the chaser's parts are from a scene at a configuration.

#include "safedock/systems/satellite/satellite_dynamics.h"

namespace safedock {

/// Signed distances at one configuration [m]: > 0 apart, <= 0 touching or overlapping.
struct Clearance {
  /// The smallest distance from a chaser part (body, link 1, link 2) to an obstacle of
  /// the scene (the target's parts).
  double to_obstacles = 0.0;
  /// The smallest distance over every checked pair: the obstacle pairs and the
  /// chaser's own non-adjacent pair (body/link 2). <= 0 is a collision.
  double smallest = 0.0;
};

/// The distances of the chaser to a scene as a function of the configuration q (9, as
/// SatelliteDynamics). A small interface so that the systems layer can record
/// clearances without knowing the collision library: planning's SceneClearance
/// (planning/scene_clearance.h) implements it with FCL, a test with a formula.
/// Implementations must be thread-safe (environments are stepped on several threads).
class ConfigurationClearance {
 public:
  virtual ~ConfigurationClearance() = default;
  /// The clearance at configuration `q`.
  virtual Clearance Measure(const Vector9d& q) const = 0;
  /// The componentwise minimum of Measure(q) and `bound`, exact: a running minimum's
  /// next value. An implementation may skip the work that cannot go below `bound`
  /// (SceneClearance skips the pairs its bounding spheres rule out). Requires
  /// bound.smallest <= bound.to_obstacles (as every Clearance has). Default: Measure.
  virtual Clearance MinWith(const Vector9d& q, const Clearance& bound) const;
};

inline Clearance ConfigurationClearance::MinWith(const Vector9d& q, const Clearance& bound) const {
  const Clearance c = Measure(q);
  return {c.to_obstacles < bound.to_obstacles ? c.to_obstacles : bound.to_obstacles,
          c.smallest < bound.smallest ? c.smallest : bound.smallest};
}

}  // namespace safedock
