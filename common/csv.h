#pragma once
/// @file
/// ReadNumericCsv: a numeric CSV table with a header, checked cell by cell.

#include <istream>
#include <string>
#include <vector>

#include "safedock/common/format.h"  // FormatDouble, for the writers of CSV cells

namespace safedock {

/// A numeric table read from a CSV file.
struct NumericCsv {
  std::string path;                        ///< where it was read from
  std::vector<std::string> header;         ///< column names
  std::vector<std::vector<double>> rows;   ///< values, one vector per data row
  std::vector<int> line_numbers;           ///< 1-based file line of each row
};

/// Reads `path`: a header line, then rows of finite numbers, one per header column.
/// Blank lines are skipped. Throws std::runtime_error "path:line: what was wrong"
/// for a missing file, a wrong number of columns, a cell that is not a number, NaN
/// or infinity. If `expected_header` is not empty, the header must equal it. The
/// columns named in `may_be_nan` may hold NaN ("not measured"; infinity is still refused).
NumericCsv ReadNumericCsv(const std::string& path, const std::vector<std::string>& expected_header = {},
                          const std::vector<std::string>& may_be_nan = {});
/// As ReadNumericCsv, from `text` held in memory; messages name `source`:line.
NumericCsv ParseNumericCsv(const std::string& text, const std::string& source,
                           const std::vector<std::string>& expected_header = {},
                           const std::vector<std::string>& may_be_nan = {});
/// As ReadNumericCsv, from the stream `in`; messages name `source`:line.
NumericCsv ParseNumericCsv(std::istream& in, const std::string& source, const std::vector<std::string>& expected_header,
                           const std::vector<std::string>& may_be_nan);

}  // namespace safedock
