#pragma once
// Reading the source tree's files from a test (SAFEDOCK_SOURCE_DIR), and the part of a
// doc between two marker lines (the generated tables the docs tests compare).
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>
#include <string>

namespace safedock::test {

// The file `relative` of the source tree as text.
inline std::string SourceFile(const std::string& relative) {
  std::ifstream in(std::string(SAFEDOCK_SOURCE_DIR) + "/" + relative, std::ios::binary);
  REQUIRE(in);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The text of source file `relative` between the line `begin` (with its newline) and `end`.
inline std::string DocSection(const std::string& relative, const std::string& begin, const std::string& end) {
  const std::string doc = SourceFile(relative);
  const std::size_t from = doc.find(begin);
  REQUIRE(from != std::string::npos);
  const std::size_t to = doc.find(end, from);
  REQUIRE(to != std::string::npos);
  return doc.substr(from + begin.size(), to - from - begin.size());
}

}  // namespace safedock::test
