#include "safedock/planning/scene.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "safedock/common/format.h"
#include "safedock/common/input_file.h"
#include "safedock/common/internal/yaml_reader.h"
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

// Throws a check's message; `paths` name the keys it is about, most relevant first
// (the parser uses them to find a line).
using Reporter = std::function<void(std::initializer_list<std::string> paths, const std::string& message)>;

void RequireFiniteVector(const Eigen::VectorXd& v, const std::string& name, const Reporter& fail) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      const std::string element = name + "[" + std::to_string(i) + "]";
      fail({element}, element + " = " + FormatDouble(v[i]) + " is not finite");
    }
  }
}

void RequirePositive(double v, const std::string& name, const Reporter& fail) {
  if (!(v > 0.0) || !std::isfinite(v)) fail({name}, name + " = " + FormatDouble(v) + " must be > 0 and finite");
}

// Scene::Validate's checks (but the chaser's parameters), shared with ParseScene.
void Check(const Scene& s, const Reporter& fail) {
  RequireFiniteVector(s.body_pose, "chaser.body_pose", fail);
  RequireFiniteVector(s.start, "chaser.start", fail);
  RequireFiniteVector(s.joint_lower, "chaser.joint_lower", fail);
  RequireFiniteVector(s.joint_upper, "chaser.joint_upper", fail);
  for (int j = 0; j < 3; ++j) {
    const std::string index = "[" + std::to_string(j) + "]";
    for (const auto& [key, value] : {std::pair<const char*, double>{"chaser.joint_lower", s.joint_lower[j]},
                                    std::pair<const char*, double>{"chaser.joint_upper", s.joint_upper[j]}}) {
      if (std::abs(value) > Scene::kMaxJointLimit) {
        fail({key + index}, key + index + " = " + FormatDouble(value) + " rad is out of range, expected -" +
                                FormatDouble(Scene::kMaxJointLimit) + " <= " + key + index + " <= " +
                                FormatDouble(Scene::kMaxJointLimit) + " (two whole turns either way)");
      }
    }
    if (!(s.joint_lower[j] < s.joint_upper[j])) {
      fail({"chaser.joint_lower" + index, "chaser.joint_upper" + index},
           "chaser.joint_lower" + index + " = " + FormatDouble(s.joint_lower[j]) + " is not below chaser.joint_upper" +
               index + " = " + FormatDouble(s.joint_upper[j]));
    }
    if (s.start[j] < s.joint_lower[j] || s.start[j] > s.joint_upper[j]) {
      fail({"chaser.start" + index, "chaser.joint_lower" + index, "chaser.joint_upper" + index},
           "chaser.start" + index + " = " + FormatDouble(s.start[j]) + " is outside the joint limits [" +
               FormatDouble(s.joint_lower[j]) + ", " + FormatDouble(s.joint_upper[j]) + "]");
    }
  }
  RequireFiniteVector(s.target_pose, "target.pose", fail);
  std::set<std::string> names;
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    const SceneObstacle& o = s.obstacles[i];
    const std::string key = "target.parts[" + std::to_string(i) + "]";
    if (o.name.empty()) fail({key + ".name"}, key + ".name is empty");
    if (!names.insert(o.name).second) fail({key + ".name"}, key + ".name = '" + o.name + "' is used twice");
    RequireFiniteVector(o.center, key + ".center", fail);
    RequireFiniteVector(o.rpy, key + ".rpy", fail);
    if (o.shape == SceneObstacle::Shape::kBox) {
      for (int j = 0; j < 3; ++j) RequirePositive(o.size[j], key + ".box[" + std::to_string(j) + "]", fail);
    } else {
      RequirePositive(o.radius, key + ".cylinder.radius", fail);
      RequirePositive(o.length, key + ".cylinder.length", fail);
    }
  }
  RequireFiniteVector(s.grasp_point, "grasp.point", fail);
  RequireFiniteVector(s.approach, "grasp.approach", fail);
  if (!(s.approach.norm() > 1e-12)) fail({"grasp.approach"}, "grasp.approach is the zero vector");
  RequirePositive(s.standoff, "grasp.standoff", fail);
}

}  // namespace

void Scene::Validate() const {
  chaser.Validate();
  Check(*this, [](std::initializer_list<std::string>, const std::string& message) {
    throw std::invalid_argument(message);
  });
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

using internal::Finiteness;
using internal::YamlMapReader;
using internal::YamlValue;

// A size that must be > 0 (finite already).
void RequirePositive(const YamlValue& value, double v) {
  if (!(v > 0.0)) value.Fail(value.path() + " = " + value.node().Scalar() + " must be > 0");
}

double PositiveNumber(const YamlValue& value) {
  const double v = value.Number(Finiteness::kFinite);
  RequirePositive(value, v);
  return v;
}

void ReadChaser(YamlMapReader c, Scene* s) {
  c.OptionalNumbers("body_pose", &s->body_pose, Finiteness::kFinite);
  const std::optional<YamlValue> start = c.Find("start");
  if (start) start->Numbers(&s->start, Finiteness::kFinite);
  c.OptionalNumbers("joint_lower", &s->joint_lower, Finiteness::kFinite);
  c.OptionalNumbers("joint_upper", &s->joint_upper, Finiteness::kFinite);
  c.RefuseUnknownKeys();
  if (!start) return;
  const std::vector<YamlValue> angles = start->Elements(3, "a sequence of 3 finite numbers");
  for (int j = 0; j < 3; ++j) {
    if (s->start[j] < s->joint_lower[j] || s->start[j] > s->joint_upper[j]) {
      const YamlValue& angle = angles[static_cast<size_t>(j)];
      angle.Fail(angle.path() + " = " + angle.node().Scalar() + " is outside the joint limits [" +
                 FormatDouble(s->joint_lower[j]) + ", " + FormatDouble(s->joint_upper[j]) + "]");
    }
  }
}

SceneObstacle ReadPart(const YamlValue& part, const std::vector<SceneObstacle>& earlier) {
  YamlMapReader p = part.Map();
  const std::string& key = part.path();
  SceneObstacle o;
  const YamlValue name = p.Get("name", "a string");
  o.name = name.String();
  const std::optional<YamlValue> box = p.Find("box");
  const std::optional<YamlValue> cylinder = p.Find("cylinder");
  if (box && cylinder) p.Fail(key + " has both box and cylinder, expected one shape");
  if (box) {
    o.shape = SceneObstacle::Shape::kBox;
    const std::vector<YamlValue> edges = box->Elements(3, "a sequence of 3 finite numbers");
    for (int j = 0; j < 3; ++j) o.size[j] = PositiveNumber(edges[static_cast<size_t>(j)]);
  } else if (cylinder) {
    o.shape = SceneObstacle::Shape::kCylinder;
    YamlMapReader cyl = cylinder->Map();
    if (!cyl.Has("radius") || !cyl.Has("length")) cyl.Fail(key + ".cylinder needs radius and length");
    o.radius = PositiveNumber(cyl.Get("radius", "a number"));
    o.length = PositiveNumber(cyl.Get("length", "a number"));
    cyl.RefuseUnknownKeys();
  } else {
    p.Fail(key + " has no shape, expected box: [lx, ly, lz] or cylinder: {radius, length}");
  }
  p.OptionalNumbers("center", &o.center, Finiteness::kFinite);
  p.OptionalNumbers("rpy", &o.rpy, Finiteness::kFinite);
  p.RefuseUnknownKeys();
  for (const SceneObstacle& other : earlier) {
    if (other.name == o.name) name.Fail(key + ".name = '" + o.name + "' is used twice");
  }
  return o;
}

void ReadTarget(YamlMapReader t, Scene* s) {
  t.OptionalNumbers("pose", &s->target_pose, Finiteness::kFinite);
  if (const auto parts = t.Find("parts")) {
    s->obstacles.clear();
    for (const YamlValue& part : parts->Elements("a list of parts")) s->obstacles.push_back(ReadPart(part, s->obstacles));
  }
  t.RefuseUnknownKeys();
}

void ReadGrasp(YamlMapReader g, Scene* s) {
  g.OptionalNumbers("point", &s->grasp_point, Finiteness::kFinite);
  const std::optional<YamlValue> approach = g.Find("approach");
  if (approach) approach->Numbers(&s->approach, Finiteness::kFinite);
  if (const auto standoff = g.Find("standoff")) s->standoff = PositiveNumber(*standoff);
  g.RefuseUnknownKeys();
  if (approach && !(s->approach.norm() > 1e-12)) approach->Fail("grasp.approach is the zero vector");
}

}  // namespace

Scene ParseScene(const std::string& yaml, const std::string& source) {
  internal::YamlDocument document(source, "the scene");
  YamlMapReader root = document.Root(yaml);
  Scene s = DefaultDockingScene();
  ReadChaser(root.Map("chaser"), &s);
  ReadTarget(root.Map("target"), &s);
  ReadGrasp(root.Map("grasp"), &s);
  root.RefuseUnknownKeys();
  s.chaser.Validate();  // not read from the file
  Check(s, [&document](std::initializer_list<std::string> paths, const std::string& message) {
    document.Fail(paths, message);
  });
  return s;
}

Scene LoadScene(const std::string& path) {
  RequireRegularFile(path, "scene file");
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
    for (Eigen::Index i = 0; i < v.size(); ++i) t += (i ? ", " : "") + FormatDouble(v[i]);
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
      out << "      cylinder: {radius: " << FormatDouble(o.radius) << ", length: " << FormatDouble(o.length) << "}  # axis: own z\n";
    }
    out << "      center: " << list(o.center) << "\n      rpy: " << list(o.rpy) << "\n";
  }
  out << "grasp:\n"
      << "  point: " << list(s.grasp_point) << "  # in T [m]\n"
      << "  approach: " << list(s.approach) << "  # direction of the gripper's motion onto the point, in T\n"
      << "  standoff: " << FormatDouble(s.standoff) << "  # tip distance from the point at the goal [m]\n";
  return out.str();
}

}  // namespace safedock
