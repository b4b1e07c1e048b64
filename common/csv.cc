#include "safedock/common/csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "safedock/common/input_file.h"

namespace safedock {

namespace {

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
  return out;
}

}  // namespace

NumericCsv ReadNumericCsv(const std::string& path, const std::vector<std::string>& expected_header,
                          const std::vector<std::string>& may_be_nan) {
  RequireRegularFile(path, "CSV file");
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the file");
  return ParseNumericCsv(in, path, expected_header, may_be_nan);
}

NumericCsv ParseNumericCsv(const std::string& text, const std::string& source,
                           const std::vector<std::string>& expected_header, const std::vector<std::string>& may_be_nan) {
  std::istringstream in(text);
  return ParseNumericCsv(in, source, expected_header, may_be_nan);
}

NumericCsv ParseNumericCsv(std::istream& in, const std::string& path, const std::vector<std::string>& expected_header,
                           const std::vector<std::string>& may_be_nan) {
  NumericCsv table;
  table.path = path;
  std::string line;
  int line_number = 0;
  bool have_header = false;
  std::vector<bool> nan_allowed;  // per column, from the header
  while (std::getline(in, line)) {
    ++line_number;
    if (Trim(line).empty()) continue;
    std::vector<std::string> cells = SplitCells(line);
    for (auto& c : cells) c = Trim(c);
    const std::string where = path + ":" + std::to_string(line_number) + ": ";
    if (!have_header) {
      table.header = cells;
      have_header = true;
      for (const std::string& name : table.header) {
        nan_allowed.push_back(std::find(may_be_nan.begin(), may_be_nan.end(), name) != may_be_nan.end());
      }
      if (!expected_header.empty() && table.header != expected_header) {
        throw std::runtime_error(where + "header is '" + Join(table.header) + "', expected '" +
                                 Join(expected_header) + "'");
      }
      continue;
    }
    if (cells.size() != table.header.size()) {
      throw std::runtime_error(where + "has " + std::to_string(cells.size()) + " columns, expected " +
                               std::to_string(table.header.size()) + " (" + Join(table.header) + ")");
    }
    std::vector<double> row(cells.size());
    for (size_t j = 0; j < cells.size(); ++j) {
      const std::string& c = cells[j];
      double v = 0.0;
      const char* end = c.data() + c.size();
      auto [ptr, ec] = std::from_chars(c.data(), end, v);
      if (c.empty() || ec != std::errc() || ptr != end) {
        throw std::runtime_error(where + "column '" + table.header[j] + "' is '" + c + "', expected a number");
      }
      if (std::isnan(v) && nan_allowed[j]) {
        row[j] = v;
        continue;
      }
      if (!std::isfinite(v)) {
        throw std::runtime_error(where + "column '" + table.header[j] + "' is '" + c + "', expected a finite number");
      }
      row[j] = v;
    }
    table.rows.push_back(std::move(row));
    table.line_numbers.push_back(line_number);
  }
  if (!have_header) throw std::runtime_error(path + ":1: the file is empty, expected a header line");
  return table;
}

}  // namespace safedock
