#include "safedock/common/trajectories/reference_file.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "safedock/common/csv.h"
#include "safedock/common/input_file.h"
#include "safedock/common/internal/yaml_reader.h"

namespace safedock {

namespace {

const char* const kNames[9] = {"x", "y", "z", "phi", "theta", "psi", "theta1", "psi1", "theta2"};

using internal::Finiteness;
using internal::YamlMapReader;
using internal::YamlValue;

// A scalar that must be exactly `expected` (a format tag).
void RequireText(YamlMapReader& map, const std::string& key, const std::string& expected) {
  const YamlValue value = map.Get(key, expected);
  const std::string& text = value.Scalar(expected);
  if (text != expected) value.Fail(value.path() + " = '" + text + "', expected " + expected);
}

// The knots: at least two finite, strictly increasing times.
std::vector<double> Knots(YamlMapReader& spline) {
  const std::vector<YamlValue> knots =
      spline.Get("knots", "a list of at least 2 times").Elements("a list of at least 2 times");
  if (knots.size() < 2) {
    spline.Fail("spline.knots has " + std::to_string(knots.size()) + " entries, expected a list of at least 2 times");
  }
  std::vector<double> t(knots.size());
  for (size_t k = 0; k < knots.size(); ++k) {
    t[k] = knots[k].Number(Finiteness::kFinite);
    if (k > 0 && !(t[k] > t[k - 1])) {
      knots[k].Fail(knots[k].path() + " = " + knots[k].node().Scalar() +
                    " does not exceed the previous knot, expected strictly increasing knots");
    }
  }
  return t;
}

// One row of 9 finite numbers per knot.
Eigen::MatrixXd Rows(YamlMapReader& spline, const std::string& key, size_t rows) {
  const std::string expected = "a list of rows of 9 numbers, one per knot";
  const YamlValue value = spline.Get(key, expected);
  const std::vector<YamlValue> elements = value.Elements(expected);
  if (elements.size() != rows) {
    value.Fail(value.path() + " has " + std::to_string(elements.size()) + " rows, expected one per knot (" +
               std::to_string(rows) + ")");
  }
  Eigen::MatrixXd m(rows, 9);
  for (size_t k = 0; k < rows; ++k) {
    Eigen::Matrix<double, 9, 1> row;
    elements[k].Numbers(&row, Finiteness::kFinite);
    m.row(static_cast<Eigen::Index>(k)) = row.transpose();
  }
  return m;
}

}  // namespace

std::shared_ptr<const QuinticSpline> ParseReferenceFile(const std::string& yaml, const std::string& source) {
  internal::YamlDocument document(source, "the reference file");
  YamlMapReader root = document.Root(yaml);
  RequireText(root, "format", kReferenceFileFormat);
  YamlMapReader spline = root.Get("spline", "a map").Map();
  for (const char* informational : {"funnel", "scene", "certificate", "plan"}) {
    if (const auto block = root.Find(informational)) block->RefuseDuplicateKeys();
  }
  root.RefuseUnknownKeys();
  RequireText(spline, "type", "quintic-hermite");
  if (const auto names = spline.Find("names")) {
    const std::vector<YamlValue> elements = names->Elements(9, "a list of the 9 names");
    for (size_t j = 0; j < 9; ++j) {
      const std::string& name = elements[j].Scalar(kNames[j]);
      if (name != kNames[j]) elements[j].Fail(elements[j].path() + " = '" + name + "', expected " + kNames[j]);
    }
  }
  std::vector<double> t = Knots(spline);
  Eigen::MatrixXd v = Rows(spline, "values", t.size());
  Eigen::MatrixXd d = Rows(spline, "first_derivatives", t.size());
  Eigen::MatrixXd dd = Rows(spline, "second_derivatives", t.size());
  spline.RefuseUnknownKeys();
  return std::make_shared<const QuinticSpline>(std::move(t), std::move(v), std::move(d), std::move(dd));
}

std::shared_ptr<const QuinticSpline> LoadReferenceFile(const std::string& path) {
  RequireRegularFile(path, "reference file");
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
