#include "safedock/planning/collision_world.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "safedock/systems/satellite/rotations.h"

namespace safedock {

namespace {

// A rotation whose z axis is the unit vector `axis` (FCL capsules and cylinders lie along z).
Eigen::Matrix3d AlignZ(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d z = axis.normalized();
  const Eigen::Vector3d helper = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = helper.cross(z).normalized();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return r;
}

fcl::Transform3d Pose(const Eigen::Vector3d& center, const Eigen::Matrix3d& rotation) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = rotation;
  tf.translation() = center;
  return tf;
}

// Signed distance from x to a box (half extents `half`) or capped cylinder, x in the
// solid's own frame: the exact (convex) signed distance functions.
double BoxSdf(const Eigen::Vector3d& x, const Eigen::Vector3d& half) {
  const Eigen::Vector3d q = x.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double CylinderSdf(const Eigen::Vector3d& x, double radius, double half_length) {
  const double radial = std::hypot(x.x(), x.y()) - radius;
  const double axial = std::abs(x.z()) - half_length;
  return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0)) + std::min(std::max(radial, axial), 0.0);
}

// min over the segment a-b of the convex function f, by golden-section search
// (to 1e-10 of the segment); returns the minimiser in *at.
template <typename F>
double MinAlongSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, F&& f, Eigen::Vector3d* at) {
  constexpr double kGolden = 0.6180339887498949;
  double lo = 0.0, hi = 1.0;
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  double f1 = f(a + x1 * (b - a)), f2 = f(a + x2 * (b - a));
  while (hi - lo > 1e-10) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kGolden * (hi - lo);
      f1 = f(a + x1 * (b - a));
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kGolden * (hi - lo);
      f2 = f(a + x2 * (b - a));
    }
  }
  double best = std::min(f1, f2), s = f1 <= f2 ? x1 : x2;
  for (double end : {0.0, 1.0}) {
    const double fe = f(a + end * (b - a));
    if (fe < best) {
      best = fe;
      s = end;
    }
  }
  *at = a + s * (b - a);
  return best;
}

}  // namespace

struct CollisionWorld::Impl {
  Scene scene;
  SatelliteDynamics dynamics;
  std::vector<CollisionPair> pairs;
  std::shared_ptr<fcl::Boxd> body;
  std::shared_ptr<fcl::Capsuled> link1, link2;
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> obstacles;
  std::vector<fcl::Transform3d> obstacle_poses;

  explicit Impl(const Scene& s) : scene(s), dynamics(s.chaser) {
    const SatelliteParameters& p = s.chaser;
    body = std::make_shared<fcl::Boxd>(p.body_length, p.body_width, p.body_height);
    link1 = std::make_shared<fcl::Capsuled>(p.link_radius, p.link1_length);
    link2 = std::make_shared<fcl::Capsuled>(p.link_radius, p.link2_length);
    for (int i = 0; i < static_cast<int>(s.obstacles.size()); ++i) {
      const SceneObstacle& o = s.obstacles[static_cast<size_t>(i)];
      if (o.shape == SceneObstacle::Shape::kBox) {
        obstacles.push_back(std::make_shared<fcl::Boxd>(o.size.x(), o.size.y(), o.size.z()));
      } else {
        obstacles.push_back(std::make_shared<fcl::Cylinderd>(o.radius, o.length));
      }
      Eigen::Vector3d c;
      Eigen::Matrix3d r;
      s.ObstaclePose(i, &c, &r);
      obstacle_poses.push_back(Pose(c, r));
    }
    pairs.push_back({ChaserPart::kBody, -1, "body/link2"});
    const char* part_names[3] = {"body", "link1", "link2"};
    for (ChaserPart part : {ChaserPart::kBody, ChaserPart::kLink1, ChaserPart::kLink2}) {
      for (int i = 0; i < static_cast<int>(s.obstacles.size()); ++i) {
        pairs.push_back({part, i, std::string(part_names[static_cast<int>(part)]) + "/" + s.obstacles[i].name});
      }
    }
  }

  // Poses of body, link 1, link 2 at q.
  void ChaserPoses(const Vector9d& q, fcl::Transform3d* tb, fcl::Transform3d* t1, fcl::Transform3d* t2) const {
    const SatelliteKinematics k = dynamics.ForwardKinematics(q);
    *tb = Pose(k.body_position, k.body_rotation);
    const Capsule& c1 = k.link1_capsule;
    const Capsule& c2 = k.link2_capsule;
    *t1 = Pose(0.5 * (c1.a + c1.b), AlignZ(c1.b - c1.a));
    *t2 = Pose(0.5 * (c2.a + c2.b), AlignZ(c2.b - c2.a));
  }

  // FCL 0.7's signed distance (libccd EPA) can abort on an assertion for some
  // penetrating capsule-box configurations, so FCL computes the unsigned distance
  // (GJK) and an overlapping pair's negative value is computed here: for a capsule
  // (every pair but body/obstacle), min over its axis of the other solid's exact
  // signed distance function, minus the radius (negative iff they overlap; the depth
  // of the deepest capsule point); for the body box against an obstacle, FCL's
  // contact penetration depth. Nearest points are then both set to the deepest point.
  void Penetration(const CollisionPair& pair, const fcl::Transform3d& ta, const fcl::CollisionGeometryd* b,
                   const fcl::Transform3d& tb, fcl::DistanceResultd* result) const {
    const double r = scene.chaser.link_radius;
    const auto sdf_of = [&](const fcl::CollisionGeometryd* g, const fcl::Transform3d& tf) {
      return [g, tf](const Eigen::Vector3d& x) {
        const Eigen::Vector3d local = tf.inverse() * x;
        if (const auto* box = dynamic_cast<const fcl::Boxd*>(g)) return BoxSdf(local, 0.5 * box->side);
        const auto* cyl = static_cast<const fcl::Cylinderd*>(g);
        return CylinderSdf(local, cyl->radius, 0.5 * cyl->lz);
      };
    };
    if (pair.part == ChaserPart::kBody && pair.obstacle >= 0) {
      fcl::CollisionRequestd request(1, true);
      fcl::CollisionResultd contacts;
      fcl::collide(body.get(), ta, b, tb, request, contacts);
      const double depth = contacts.numContacts() > 0 ? contacts.getContact(0).penetration_depth : 0.0;
      result->min_distance = -std::abs(depth);
      if (contacts.numContacts() > 0) result->nearest_points[0] = result->nearest_points[1] = contacts.getContact(0).pos;
      return;
    }
    // The capsule is the pair's part (link 1 or 2) or, for body/link2, the other body.
    const bool capsule_is_b = pair.obstacle < 0;
    const fcl::Transform3d& tc = capsule_is_b ? tb : ta;
    const double half = 0.5 * (pair.part == ChaserPart::kLink1 ? scene.chaser.link1_length : scene.chaser.link2_length);
    const Eigen::Vector3d axis_a = tc * Eigen::Vector3d(0.0, 0.0, -half), axis_b = tc * Eigen::Vector3d(0.0, 0.0, half);
    const auto sdf = capsule_is_b ? sdf_of(body.get(), ta) : sdf_of(b, tb);
    Eigen::Vector3d deepest;
    result->min_distance = MinAlongSegment(axis_a, axis_b, sdf, &deepest) - r;
    result->nearest_points[0] = result->nearest_points[1] = deepest;
  }

  // Pair p's FCL distance (and the signed depth if it overlaps) at the chaser poses
  // tb, t1, t2 (ChaserPoses).
  fcl::DistanceResultd PairDistanceAt(size_t p, const fcl::Transform3d& tb, const fcl::Transform3d& t1,
                                      const fcl::Transform3d& t2, bool nearest) const {
    fcl::DistanceRequestd request(nearest, false);
    request.gjk_solver_type = fcl::GST_LIBCCD;
    request.distance_tolerance = 1e-9;
    const CollisionPair& pair = pairs[p];
    const fcl::CollisionGeometryd* a = nullptr;
    const fcl::Transform3d* ta = nullptr;
    switch (pair.part) {
      case ChaserPart::kBody: a = body.get(); ta = &tb; break;
      case ChaserPart::kLink1: a = link1.get(); ta = &t1; break;
      case ChaserPart::kLink2: a = link2.get(); ta = &t2; break;
    }
    const fcl::CollisionGeometryd* b;
    const fcl::Transform3d* tob;
    if (pair.obstacle < 0) {  // body/link2: the part is the body, the other is link 2
      b = link2.get();
      tob = &t2;
    } else {
      b = obstacles[static_cast<size_t>(pair.obstacle)].get();
      tob = &obstacle_poses[static_cast<size_t>(pair.obstacle)];
    }
    fcl::DistanceResultd result;
    fcl::distance(a, *ta, b, *tob, request, result);
    if (!(result.min_distance > 0.0)) Penetration(pair, *ta, b, *tob, &result);
    return result;
  }

  template <typename Visit>
  void ForEachPair(const Vector9d& q, bool nearest, Visit&& visit) const {
    fcl::Transform3d tb, t1, t2;
    ChaserPoses(q, &tb, &t1, &t2);
    for (size_t p = 0; p < pairs.size(); ++p) visit(p, PairDistanceAt(p, tb, t1, t2, nearest));
  }

  // The radius of a sphere about obstacle i's centre that holds it.
  double ObstacleRadius(int i) const {
    const SceneObstacle& o = scene.obstacles[static_cast<size_t>(i)];
    if (o.shape == SceneObstacle::Shape::kBox) return 0.5 * o.size.norm();
    return std::hypot(o.radius, 0.5 * o.length);
  }

  // A lower bound on the distance between `part` (at its pose `tp`) and the sphere of
  // radius `radius` about `centre`: the part's exact distance to the centre (the box's,
  // or the capsule axis's minus its radius) minus the sphere's radius.
  double PartSphereGap(ChaserPart part, const fcl::Transform3d& tp, const Eigen::Vector3d& centre,
                       double radius) const {
    const SatelliteParameters& c = scene.chaser;
    const Eigen::Vector3d local = tp.linear().transpose() * (centre - tp.translation());
    if (part == ChaserPart::kBody) {
      const Eigen::Vector3d half(0.5 * c.body_length, 0.5 * c.body_width, 0.5 * c.body_height);
      return (local.cwiseAbs() - half).cwiseMax(0.0).norm() - radius;
    }
    const double half = 0.5 * (part == ChaserPart::kLink1 ? c.link1_length : c.link2_length);
    const Eigen::Vector3d on_axis(0.0, 0.0, std::clamp(local.z(), -half, half));
    return (local - on_axis).norm() - c.link_radius - radius;
  }

  // The smallest obstacle-pair distance, and the smallest over every pair. Branch and
  // bound: the obstacle pairs in the order of a lower bound on their distance
  // (PartSphereGap to the obstacle's bounding sphere), each exact pair tightening the
  // best so far, stopping where the bound reaches it. The minimum is the one over all
  // pairs (no bound exceeds its pair's distance); only pairs that cannot be it are skipped.
  // *to_obstacles and *smallest enter as upper bounds (the minima are taken with them).
  void Smallest(const Vector9d& q, double* to_obstacles, double* smallest) const {
    fcl::Transform3d tb, t1, t2;
    ChaserPoses(q, &tb, &t1, &t2);
    thread_local std::vector<std::pair<double, size_t>> order;
    order.clear();
    for (size_t p = 0; p < pairs.size(); ++p) {
      const CollisionPair& pair = pairs[p];
      if (pair.obstacle < 0) continue;
      const fcl::Transform3d& tp = pair.part == ChaserPart::kBody ? tb : pair.part == ChaserPart::kLink1 ? t1 : t2;
      order.emplace_back(PartSphereGap(pair.part, tp, obstacle_poses[static_cast<size_t>(pair.obstacle)].translation(),
                                       ObstacleRadius(pair.obstacle)),
                         p);
    }
    std::sort(order.begin(), order.end());
    double best = *to_obstacles;  // the caller's upper bound (+inf: the exact minimum)
    for (const auto& [bound, p] : order) {
      if (bound >= best) break;
      best = std::min(best, PairDistanceAt(p, tb, t1, t2, false).min_distance);
    }
    *to_obstacles = best;
    *smallest = std::min(*smallest, best);
    // body/link2 (pair 0): computed unless the body is farther from link 2's bounding
    // sphere than the smallest so far.
    const double link2_sphere = 0.5 * scene.chaser.link2_length + scene.chaser.link_radius;
    if (PartSphereGap(ChaserPart::kBody, tb, t2.translation(), link2_sphere) < *smallest) {
      *smallest = std::min(*smallest, PairDistanceAt(0, tb, t1, t2, false).min_distance);
    }
  }
};

CollisionWorld::CollisionWorld(const Scene& scene) {
  scene.Validate();
  impl_ = std::make_unique<Impl>(scene);
}

CollisionWorld::~CollisionWorld() = default;

const Scene& CollisionWorld::scene() const { return impl_->scene; }
const std::vector<CollisionPair>& CollisionWorld::pairs() const { return impl_->pairs; }
const SatelliteDynamics& CollisionWorld::dynamics() const { return impl_->dynamics; }

void CollisionWorld::Distances(const Vector9d& q, std::vector<PairDistance>* out) const {
  out->resize(impl_->pairs.size());
  impl_->ForEachPair(q, true, [&](size_t p, const fcl::DistanceResultd& r) {
    (*out)[p].distance = r.min_distance;
    (*out)[p].point_on_part = r.nearest_points[0];
    (*out)[p].point_on_other = r.nearest_points[1];
  });
}

void CollisionWorld::SmallestDistances(const Vector9d& q, double* to_obstacles, double* smallest) const {
  impl_->Smallest(q, to_obstacles, smallest);
}

void CollisionWorld::Distances(const Vector9d& q, Eigen::VectorXd* out) const {
  out->resize(static_cast<Eigen::Index>(impl_->pairs.size()));
  impl_->ForEachPair(q, false,
                     [&](size_t p, const fcl::DistanceResultd& r) { (*out)[static_cast<Eigen::Index>(p)] = r.min_distance; });
}

void CollisionWorld::Distances(const Eigen::Vector3d& q2, Eigen::VectorXd* out) const {
  out->resize(static_cast<Eigen::Index>(impl_->pairs.size()));
  impl_->ForEachPair(impl_->scene.Configuration(q2), false,
                     [&](size_t p, const fcl::DistanceResultd& r) { (*out)[static_cast<Eigen::Index>(p)] = r.min_distance; });
}

void CollisionWorld::DistanceGradients(const Eigen::Vector3d& q2, Eigen::VectorXd* distances,
                                       Eigen::MatrixXd* gradients) const {
  const Impl& w = *impl_;
  const SatelliteParameters& prm = w.scene.chaser;
  const Vector9d q = w.scene.Configuration(q2);
  const SatelliteKinematics k = w.dynamics.ForwardKinematics(q);
  const Eigen::Matrix3d& rb = k.body_rotation;
  const double t1 = q2[0], p1 = q2[1], t12 = q2[0] + q2[2];
  const Eigen::Vector3d a(-std::sin(p1), std::cos(p1), 0.0);
  const Eigen::Vector3d e1(-std::sin(t1) * std::cos(p1), -std::sin(t1) * std::sin(p1), std::cos(t1));
  const Eigen::Vector3d e12(-std::sin(t12) * std::cos(p1), -std::sin(t12) * std::sin(p1), std::cos(t12));
  // d p / d q2 (3 x 3, in N) of the axis point of link `part` nearest to `x`.
  const auto jacobian = [&](ChaserPart part, const Eigen::Vector3d& x) {
    Eigen::Matrix3d j = Eigen::Matrix3d::Zero();
    if (part == ChaserPart::kLink1) {
      const Eigen::Vector3d u = (k.elbow - k.shoulder).normalized();
      const double s1 = std::clamp((x - k.shoulder).dot(u), 0.0, prm.link1_length);
      j.col(0) = rb * (s1 * e1);
      j.col(1) = rb * (s1 * std::cos(t1) * a);
    } else if (part == ChaserPart::kLink2) {
      const Eigen::Vector3d u = (k.tip - k.elbow).normalized();
      const double s2 = std::clamp((x - k.elbow).dot(u), 0.0, prm.link2_length);
      j.col(0) = rb * (prm.link1_length * e1 + s2 * e12);
      j.col(1) = rb * ((prm.link1_length * std::cos(t1) + s2 * std::cos(t12)) * a);
      j.col(2) = rb * (s2 * e12);
    }
    return j;
  };
  const auto pairs = static_cast<Eigen::Index>(w.pairs.size());
  distances->resize(pairs);
  gradients->setZero(pairs, 3);
  w.ForEachPair(q, true, [&](size_t p, const fcl::DistanceResultd& r) {
    const auto row = static_cast<Eigen::Index>(p);
    (*distances)[row] = r.min_distance;
    const Eigen::Vector3d diff = r.nearest_points[1] - r.nearest_points[0];
    if (!(r.min_distance > 0.0) || diff.norm() < 1e-12) return;
    const Eigen::Vector3d n = diff.normalized();
    const CollisionPair& pair = w.pairs[p];
    if (pair.obstacle < 0) {  // body/link2: link 2 is the other body
      gradients->row(row) = n.transpose() * jacobian(ChaserPart::kLink2, r.nearest_points[1]);
    } else {
      gradients->row(row) = -n.transpose() * jacobian(pair.part, r.nearest_points[0]);
    }
  });
}

double CollisionWorld::MinDistance(const Eigen::Vector3d& q2, int* pair) const {
  Eigen::VectorXd d;
  Distances(q2, &d);
  Eigen::Index i = 0;
  const double m = d.minCoeff(&i);
  if (pair) *pair = static_cast<int>(i);
  return m;
}

double CollisionWorld::MinSlack(const Eigen::Vector3d& q2, const Eigen::VectorXd& margins, int* pair) const {
  if (margins.size() != static_cast<Eigen::Index>(impl_->pairs.size())) {
    throw std::invalid_argument("CollisionWorld::MinSlack: " + std::to_string(margins.size()) + " margins for " +
                                std::to_string(impl_->pairs.size()) + " pairs");
  }
  Eigen::VectorXd d;
  Distances(q2, &d);
  Eigen::Index i = 0;
  const double m = (d - margins).minCoeff(&i);
  if (pair) *pair = static_cast<int>(i);
  return m;
}

}  // namespace safedock
