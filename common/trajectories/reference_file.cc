#include "safedock/common/trajectories/reference_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "safedock/common/csv.h"

namespace safedock {

namespace {

const char* const kNames[9] = {"x", "y", "z", "phi", "theta", "psi", "theta1", "psi1", "theta2"};

[[noreturn]] void Fail(const std::string& source, const YAML::Node& node, const std::string& message) {
  const int line = node.IsDefined() ? node.Mark().line + 1 : 0;
  throw std::invalid_argument(source + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + message);
}

double Number(const std::string& source, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) Fail(source, node, key + " is not a number");
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(source, node, key + " = '" + node.Scalar() + "' is not a number");
  }
  if (!std::isfinite(v)) Fail(source, node, key + " = " + node.Scalar() + " is not finite");
  return v;
}

Eigen::MatrixXd Rows(const std::string& source, const YAML::Node& spline, const std::string& key, size_t rows) {
  const YAML::Node node = spline[key];
  if (!node) Fail(source, spline, "spline." + key + " is missing");
  if (!node.IsSequence()) Fail(source, node, "spline." + key + " is not a sequence of rows");
  if (node.size() != rows) {
    Fail(source, node, "spline." + key + " has " + std::to_string(node.size()) + " rows, expected one per knot (" +
                           std::to_string(rows) + ")");
  }
  Eigen::MatrixXd m(rows, 9);
  for (size_t k = 0; k < rows; ++k) {
    const YAML::Node row = node[k];
    const std::string name = "spline." + key + "[" + std::to_string(k) + "]";
    if (!row.IsSequence() || row.size() != 9) Fail(source, row, name + " is not a row of 9 numbers");
    for (size_t j = 0; j < 9; ++j) m(k, j) = Number(source, row[j], name + "[" + std::to_string(j) + "]");
  }
  return m;
}

}  // namespace

std::shared_ptr<const QuinticSpline> ParseReferenceFile(const std::string& yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) Fail(source, root, "a planned reference file must be a map with keys format and spline");
  static const std::set<std::string> kKeys = {"format", "spline", "certificate", "plan"};
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (!kKeys.count(key)) Fail(source, entry.first, "unknown key '" + key + "', expected format, spline, certificate, plan");
  }
  const YAML::Node format = root["format"];
  if (!format) Fail(source, root, "format is missing, expected " + std::string(kReferenceFileFormat));
  if (!format.IsScalar() || format.Scalar() != kReferenceFileFormat) {
    Fail(source, format, "format = '" + (format.IsScalar() ? format.Scalar() : std::string("?")) + "', expected " +
                             kReferenceFileFormat);
  }
  const YAML::Node spline = root["spline"];
  if (!spline) Fail(source, root, "spline is missing");
  if (!spline.IsMap()) Fail(source, spline, "spline is not a map");
  static const std::set<std::string> kSplineKeys = {"type", "names", "knots", "values", "first_derivatives",
                                                    "second_derivatives"};
  for (const auto& entry : spline) {
    const std::string key = entry.first.as<std::string>();
    if (!kSplineKeys.count(key)) {
      Fail(source, entry.first,
           "unknown key 'spline." + key + "', expected type, names, knots, values, first_derivatives, second_derivatives");
    }
  }
  const YAML::Node type = spline["type"];
  if (!type) Fail(source, spline, "spline.type is missing, expected quintic-hermite");
  if (!type.IsScalar() || type.Scalar() != "quintic-hermite") {
    Fail(source, type, "spline.type = '" + (type.IsScalar() ? type.Scalar() : std::string("?")) +
                           "', expected quintic-hermite");
  }
  if (const YAML::Node names = spline["names"]) {
    if (!names.IsSequence() || names.size() != 9) Fail(source, names, "spline.names is not a list of 9 names");
    for (size_t j = 0; j < 9; ++j) {
      if (!names[j].IsScalar() || names[j].Scalar() != kNames[j]) {
        Fail(source, names[j], "spline.names[" + std::to_string(j) + "] = '" +
                                   (names[j].IsScalar() ? names[j].Scalar() : std::string("?")) + "', expected " +
                                   kNames[j]);
      }
    }
  }
  const YAML::Node knots = spline["knots"];
  if (!knots) Fail(source, spline, "spline.knots is missing");
  if (!knots.IsSequence() || knots.size() < 2) Fail(source, knots, "spline.knots is not a list of at least 2 times");
  std::vector<double> t(knots.size());
  for (size_t k = 0; k < knots.size(); ++k) {
    t[k] = Number(source, knots[k], "spline.knots[" + std::to_string(k) + "]");
    if (k > 0 && !(t[k] > t[k - 1])) {
      Fail(source, knots[k], "spline.knots[" + std::to_string(k) + "] = " + knots[k].Scalar() +
                                 " does not exceed the previous knot, expected strictly increasing knots");
    }
  }
  Eigen::MatrixXd v = Rows(source, spline, "values", t.size());
  Eigen::MatrixXd d = Rows(source, spline, "first_derivatives", t.size());
  Eigen::MatrixXd dd = Rows(source, spline, "second_derivatives", t.size());
  return std::make_shared<const QuinticSpline>(std::move(t), std::move(v), std::move(d), std::move(dd));
}

std::shared_ptr<const QuinticSpline> LoadReferenceFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("reference file '" + path + "' cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseReferenceFile(text.str(), path);
}

std::string ReferenceFileYaml(const QuinticSpline& spline) {
  if (spline.size() != 9) {
    throw std::invalid_argument("ReferenceFileYaml: the spline has " + std::to_string(spline.size()) +
                                " elements, expected 9");
  }
  std::ostringstream out;
  out << "format: " << kReferenceFileFormat << "\n";
  out << "spline:\n  type: quintic-hermite  # C2 piecewise quintic (Hermite data at the knots)\n  names: [";
  for (int j = 0; j < 9; ++j) out << (j ? ", " : "") << kNames[j];
  out << "]\n  knots: [";
  for (size_t k = 0; k < spline.knots().size(); ++k) out << (k ? ", " : "") << FormatDouble(spline.knots()[k]);
  out << "]  # s\n";
  const auto rows = [&](const char* key, const Eigen::MatrixXd& m, const char* units) {
    out << "  " << key << ":  # " << units << "\n";
    for (Eigen::Index k = 0; k < m.rows(); ++k) {
      out << "    - [";
      for (Eigen::Index j = 0; j < m.cols(); ++j) out << (j ? ", " : "") << FormatDouble(m(k, j));
      out << "]\n";
    }
  };
  rows("values", spline.values(), "m, rad");
  rows("first_derivatives", spline.first_derivatives(), "m/s, rad/s");
  rows("second_derivatives", spline.second_derivatives(), "m/s^2, rad/s^2");
  return out.str();
}

}  // namespace safedock
