#pragma once
/// @file
/// Checked conversions between NumPy arrays and Eigen for the bindings: every array
/// from Python is checked for its shape and for finite values, and a bad one raises
/// ValueError naming the argument, the shape given and the shape expected.

#include <string>

#include <Eigen/Core>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace safedock::python {

/// A float64 copy of `value` (any array-like) as a vector of `size` entries (a 1-D
/// array, or any array of exactly `size` elements when `allow_any_shape`). Throws
/// std::invalid_argument "<what> has shape (..); expected (size,)" or "<what>[i] is
/// nan; expected finite numbers".
Eigen::VectorXd ToFiniteVector(pybind11::handle value, int size, const std::string& what);
/// As ToFiniteVector, of any size.
Eigen::VectorXd ToFiniteVector(pybind11::handle value, const std::string& what);
/// `value` (array-like, shape (rows, cols)) into the column-major `cols x rows`
/// Eigen matrix `out`: row i of the array is column i of `out` (the batch layout of
/// learning/: one column per environment). Checks the shape and finiteness as above.
void ToFiniteColumns(pybind11::handle value, int rows, int cols, const std::string& what, Eigen::MatrixXd* out);

/// A new 1-D float64 array holding `vector`.
pybind11::array_t<double> ToArray(const Eigen::Ref<const Eigen::VectorXd>& vector);
/// A new (cols, rows) float64 array whose row i is column i of `matrix`.
pybind11::array_t<double> ColumnsToRows(const Eigen::MatrixXd& matrix);

/// "(2, 3)": the shape of `array` for messages.
std::string ShapeText(const pybind11::array& array);

}  // namespace safedock::python
