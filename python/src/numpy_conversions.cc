#include "numpy_conversions.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "safedock/common/format.h"

namespace py = pybind11;

namespace safedock::python {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// `value` as a C-contiguous float64 array; a value that is not numeric raises ValueError.
DoubleArray AsDoubleArray(py::handle value, const std::string& what) {
  if (value.is_none()) throw std::invalid_argument(what + " is None; expected an array of numbers");
  auto array = DoubleArray::ensure(value);  // null (error cleared) if not convertible
  if (!array) {
    throw std::invalid_argument(what + " is not an array of numbers (got " +
                                std::string(py::str(py::type::of(value).attr("__name__"))) + ")");
  }
  return array;
}

void ThrowIfNotFinite(const double* data, py::ssize_t count, const std::string& what) {
  for (py::ssize_t i = 0; i < count; ++i) {
    if (!std::isfinite(data[i])) {
      throw std::invalid_argument(what + " holds " + FormatForMessage(data[i]) + " at flat index " + std::to_string(i) +
                                  "; expected finite numbers");
    }
  }
}

}  // namespace

std::string ShapeText(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < array.ndim(); ++d) {
    if (d > 0) text += ", ";
    text += std::to_string(array.shape(d));
  }
  return text + (array.ndim() == 1 ? ",)" : ")");
}

Eigen::VectorXd ToFiniteVector(py::handle value, int size, const std::string& what) {
  DoubleArray array = AsDoubleArray(value, what);
  if (array.ndim() != 1 || array.shape(0) != size) {
    throw std::invalid_argument(what + " has shape " + ShapeText(array) + "; expected (" + std::to_string(size) + ",)");
  }
  ThrowIfNotFinite(array.data(), array.size(), what);
  return Eigen::Map<const Eigen::VectorXd>(array.data(), size);
}

Eigen::VectorXd ToFiniteVector(py::handle value, const std::string& what) {
  DoubleArray array = AsDoubleArray(value, what);
  if (array.ndim() != 1) {
    throw std::invalid_argument(what + " has shape " + ShapeText(array) + "; expected a 1-D array");
  }
  ThrowIfNotFinite(array.data(), array.size(), what);
  return Eigen::Map<const Eigen::VectorXd>(array.data(), array.shape(0));
}

void ToFiniteColumns(py::handle value, int rows, int cols, const std::string& what, Eigen::MatrixXd* out) {
  DoubleArray array = AsDoubleArray(value, what);
  if (array.ndim() != 2 || array.shape(0) != rows || array.shape(1) != cols) {
    throw std::invalid_argument(what + " has shape " + ShapeText(array) + "; expected (" + std::to_string(rows) + ", " +
                                std::to_string(cols) + ")");
  }
  ThrowIfNotFinite(array.data(), array.size(), what);
  out->resize(cols, rows);
  // A C-order rows x cols array has the memory of a column-major cols x rows matrix.
  std::memcpy(out->data(), array.data(), sizeof(double) * static_cast<std::size_t>(array.size()));
}

py::array_t<double> ToArray(const Eigen::Ref<const Eigen::VectorXd>& vector) {
  py::array_t<double> array(vector.size());
  Eigen::Map<Eigen::VectorXd>(array.mutable_data(), vector.size()) = vector;
  return array;
}

py::array_t<double> ColumnsToRows(const Eigen::MatrixXd& matrix) {
  py::array_t<double> array({matrix.cols(), matrix.rows()});
  std::memcpy(array.mutable_data(), matrix.data(), sizeof(double) * static_cast<std::size_t>(matrix.size()));
  return array;
}

}  // namespace safedock::python
