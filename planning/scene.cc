#include "safedock/planning/scene.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <numbers>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "safedock/common/csv.h"
#include "safedock/systems/satellite/rotations.h"

namespace safedock {

Eigen::Matrix3d Scene::TargetRotation() const {
  return EulerRotation(target_pose[3], target_pose[4], target_pose[5]);
}

void Scene::ObstaclePose(int i, Eigen::Vector3d* center, Eigen::Matrix3d* rotation) const {
  const SceneObstacle& o = obstacles.at(static_cast<size_t>(i));
  const Eigen::Matrix3d rt = TargetRotation();
  *center = target_pose.head<3>() + rt * o.center;
  *rotation = rt * EulerRotation(o.rpy[0], o.rpy[1], o.rpy[2]);
}

Eigen::Vector3d Scene::GraspPointInN() const { return target_pose.head<3>() + TargetRotation() * grasp_point; }

Eigen::Vector3d Scene::ApproachInN() const { return (TargetRotation() * approach).normalized(); }

Eigen::Vector3d Scene::GoalTipInN() const { return GraspPointInN() - standoff * ApproachInN(); }

Eigen::Matrix<double, 9, 1> Scene::Configuration(const Eigen::Vector3d& q2) const {
  Eigen::Matrix<double, 9, 1> q;
  q << body_pose, q2;
  return q;
}

namespace {

std::string Num(double v) { return FormatDouble(v); }

void RequireFiniteVector(const Eigen::VectorXd& v, const std::string& name) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw std::invalid_argument(name + "[" + std::to_string(i) + "] = " + Num(v[i]) + " is not finite");
    }
  }
}

void RequirePositive(double v, const std::string& name) {
  if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(name + " = " + Num(v) + " must be > 0 and finite");
}

}  // namespace

void Scene::Validate() const {
  chaser.Validate();
  RequireFiniteVector(body_pose, "chaser.body_pose");
  RequireFiniteVector(start, "chaser.start");
  RequireFiniteVector(joint_lower, "chaser.joint_lower");
  RequireFiniteVector(joint_upper, "chaser.joint_upper");
  for (int j = 0; j < 3; ++j) {
    const std::string index = "[" + std::to_string(j) + "]";
    if (!(joint_lower[j] < joint_upper[j])) {
      throw std::invalid_argument("chaser.joint_lower" + index + " = " + Num(joint_lower[j]) +
                                  " is not below chaser.joint_upper" + index + " = " + Num(joint_upper[j]));
    }
    if (start[j] < joint_lower[j] || start[j] > joint_upper[j]) {
      throw std::invalid_argument("chaser.start" + index + " = " + Num(start[j]) + " is outside the joint limits [" +
                                  Num(joint_lower[j]) + ", " + Num(joint_upper[j]) + "]");
    }
  }
  RequireFiniteVector(target_pose, "target.pose");
  std::set<std::string> names;
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const SceneObstacle& o = obstacles[i];
    const std::string key = "target.parts[" + std::to_string(i) + "]";
    if (o.name.empty()) throw std::invalid_argument(key + ".name is empty");
    if (!names.insert(o.name).second) throw std::invalid_argument(key + ".name = '" + o.name + "' is used twice");
    RequireFiniteVector(o.center, key + ".center");
    RequireFiniteVector(o.rpy, key + ".rpy");
    if (o.shape == SceneObstacle::Shape::kBox) {
      for (int j = 0; j < 3; ++j) RequirePositive(o.size[j], key + ".box[" + std::to_string(j) + "]");
    } else {
      RequirePositive(o.radius, key + ".cylinder.radius");
      RequirePositive(o.length, key + ".cylinder.length");
    }
  }
  RequireFiniteVector(grasp_point, "grasp.point");
  RequireFiniteVector(approach, "grasp.approach");
  if (!(approach.norm() > 1e-12)) throw std::invalid_argument("grasp.approach is the zero vector");
  RequirePositive(standoff, "grasp.standoff");
}

Scene DefaultDockingScene() {
  Scene s;
  s.target_pose << 1.2, 1.9, 0.75, 0.0, 0.0, 0.0;
  SceneObstacle body;
  body.name = "target_body";
  body.size = Eigen::Vector3d(0.8, 0.8, 0.8);
  SceneObstacle right;
  right.name = "right_panel";
  right.center = Eigen::Vector3d(1.2, 0.0, 0.0);
  right.size = Eigen::Vector3d(1.4, 0.7, 0.04);
  SceneObstacle left = right;
  left.name = "left_panel";
  left.center.x() = -1.2;
  SceneObstacle antenna;
  antenna.name = "antenna";
  antenna.shape = SceneObstacle::Shape::kCylinder;
  // A boom antenna on the face that looks at the chaser, pointing at it (its axis
  // along -y of T): it stands in the way of the direct joint-space motion.
  antenna.center = Eigen::Vector3d(0.65, -0.7, -0.15);
  antenna.rpy = Eigen::Vector3d(std::numbers::pi / 2.0, 0.0, 0.0);
  antenna.radius = 0.05;
  antenna.length = 0.6;
  s.obstacles = {body, right, left, antenna};
  s.grasp_point = Eigen::Vector3d(0.0, -0.4, 0.0);
  s.approach = Eigen::Vector3d::UnitY();
  s.standoff = 0.35;
  return s;
}

namespace {

[[noreturn]] void Fail(const std::string& source, const YAML::Node& node, const std::string& message) {
  const int line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  throw std::invalid_argument(source + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + message);
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  void Keys(const YAML::Node& map, const std::string& path, const std::set<std::string>& allowed) const {
    if (!map.IsMap()) Fail(source_, map, (path.empty() ? "the scene" : path) + " is not a map");
    for (const auto& entry : map) {
      const std::string key = entry.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(source_, entry.first, "unknown key '" + (path.empty() ? key : path + "." + key) + "', expected one of " + list);
      }
    }
  }

  double Number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(source_, node, key + " is not a number");
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) Fail(source_, node, key + " = " + node.Scalar() + " is not finite");
      return v;
    } catch (const YAML::Exception&) {
      Fail(source_, node, key + " = '" + node.Scalar() + "' is not a number");
    }
  }

  template <int N>
  Eigen::Matrix<double, N, 1> Vector(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != N) {
      Fail(source_, node, key + " is not a list of " + std::to_string(N) + " numbers");
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = Number(node[i], key + "[" + std::to_string(i) + "]");
    return v;
  }

  std::string String(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(source_, node, key + " is not a string");
    return node.Scalar();
  }

  void Positive(const YAML::Node& node, const std::string& key, double v) const {
    if (!(v > 0.0)) Fail(source_, node, key + " = " + node.Scalar() + " must be > 0");
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

}  // namespace

Scene ParseScene(const std::string& yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  Scene s = DefaultDockingScene();
  if (root.IsNull()) return s;
  const Reader r(source);
  r.Keys(root, "", {"chaser", "target", "grasp"});
  if (const YAML::Node c = root["chaser"]) {
    r.Keys(c, "chaser", {"body_pose", "start", "joint_lower", "joint_upper"});
    if (c["body_pose"]) s.body_pose = r.Vector<6>(c["body_pose"], "chaser.body_pose");
    if (c["start"]) s.start = r.Vector<3>(c["start"], "chaser.start");
    if (c["joint_lower"]) s.joint_lower = r.Vector<3>(c["joint_lower"], "chaser.joint_lower");
    if (c["joint_upper"]) s.joint_upper = r.Vector<3>(c["joint_upper"], "chaser.joint_upper");
    if (c["start"]) {
      for (int j = 0; j < 3; ++j) {
        if (s.start[j] < s.joint_lower[j] || s.start[j] > s.joint_upper[j]) {
          Fail(source, c["start"][j], "chaser.start[" + std::to_string(j) + "] = " + c["start"][j].Scalar() +
                                          " is outside the joint limits [" + Num(s.joint_lower[j]) + ", " +
                                          Num(s.joint_upper[j]) + "]");
        }
      }
    }
  }
  if (const YAML::Node t = root["target"]) {
    r.Keys(t, "target", {"pose", "parts"});
    if (t["pose"]) s.target_pose = r.Vector<6>(t["pose"], "target.pose");
    if (const YAML::Node parts = t["parts"]) {
      if (!parts.IsSequence()) Fail(source, parts, "target.parts is not a list");
      s.obstacles.clear();
      for (size_t i = 0; i < parts.size(); ++i) {
        const YAML::Node p = parts[i];
        const std::string key = "target.parts[" + std::to_string(i) + "]";
        r.Keys(p, key, {"name", "box", "cylinder", "center", "rpy"});
        SceneObstacle o;
        if (!p["name"]) Fail(source, p, key + ".name is missing");
        o.name = r.String(p["name"], key + ".name");
        if (p["box"] && p["cylinder"]) Fail(source, p, key + " has both box and cylinder, expected one shape");
        if (p["box"]) {
          o.shape = SceneObstacle::Shape::kBox;
          o.size = r.Vector<3>(p["box"], key + ".box");
          for (int j = 0; j < 3; ++j) r.Positive(p["box"][j], key + ".box[" + std::to_string(j) + "]", o.size[j]);
        } else if (const YAML::Node cyl = p["cylinder"]) {
          o.shape = SceneObstacle::Shape::kCylinder;
          r.Keys(cyl, key + ".cylinder", {"radius", "length"});
          if (!cyl["radius"] || !cyl["length"]) Fail(source, cyl, key + ".cylinder needs radius and length");
          o.radius = r.Number(cyl["radius"], key + ".cylinder.radius");
          o.length = r.Number(cyl["length"], key + ".cylinder.length");
          r.Positive(cyl["radius"], key + ".cylinder.radius", o.radius);
          r.Positive(cyl["length"], key + ".cylinder.length", o.length);
        } else {
          Fail(source, p, key + " has no shape, expected box: [lx, ly, lz] or cylinder: {radius, length}");
        }
        if (p["center"]) o.center = r.Vector<3>(p["center"], key + ".center");
        if (p["rpy"]) o.rpy = r.Vector<3>(p["rpy"], key + ".rpy");
        for (const SceneObstacle& other : s.obstacles) {
          if (other.name == o.name) Fail(source, p["name"], key + ".name = '" + o.name + "' is used twice");
        }
        s.obstacles.push_back(o);
      }
    }
  }
  if (const YAML::Node g = root["grasp"]) {
    r.Keys(g, "grasp", {"point", "approach", "standoff"});
    if (g["point"]) s.grasp_point = r.Vector<3>(g["point"], "grasp.point");
    if (g["approach"]) s.approach = r.Vector<3>(g["approach"], "grasp.approach");
    if (g["standoff"]) {
      s.standoff = r.Number(g["standoff"], "grasp.standoff");
      r.Positive(g["standoff"], "grasp.standoff", s.standoff);
    }
    if (g["approach"] && !(s.approach.norm() > 1e-12)) Fail(source, g["approach"], "grasp.approach is the zero vector");
  }
  try {
    s.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return s;
}

Scene LoadScene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("scene file '" + path + "' cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseScene(text.str(), path);
}

std::string SceneToYaml(const Scene& s) {
  std::ostringstream out;
  const auto list = [&](const Eigen::VectorXd& v) {
    std::string t = "[";
    for (Eigen::Index i = 0; i < v.size(); ++i) t += (i ? ", " : "") + Num(v[i]);
    return t + "]";
  };
  out << "chaser:\n"
      << "  body_pose: " << list(s.body_pose) << "  # x y z [m], phi theta psi [rad]: held while the arm moves\n"
      << "  start: " << list(s.start) << "  # theta1 psi1 theta2 [rad]\n"
      << "  joint_lower: " << list(s.joint_lower) << "\n"
      << "  joint_upper: " << list(s.joint_upper) << "\n"
      << "target:\n"
      << "  pose: " << list(s.target_pose) << "  # origin of T in N [m], roll pitch yaw [rad]\n"
      << "  parts:  # posed in T\n";
  for (const SceneObstacle& o : s.obstacles) {
    out << "    - name: " << o.name << "\n";
    if (o.shape == SceneObstacle::Shape::kBox) {
      out << "      box: " << list(o.size) << "  # edge lengths [m]\n";
    } else {
      out << "      cylinder: {radius: " << Num(o.radius) << ", length: " << Num(o.length) << "}  # axis: own z\n";
    }
    out << "      center: " << list(o.center) << "\n      rpy: " << list(o.rpy) << "\n";
  }
  out << "grasp:\n"
      << "  point: " << list(s.grasp_point) << "  # in T [m]\n"
      << "  approach: " << list(s.approach) << "  # direction of the gripper's motion onto the point, in T\n"
      << "  standoff: " << Num(s.standoff) << "  # tip distance from the point at the goal [m]\n";
  return out.str();
}

}  // namespace safedock
