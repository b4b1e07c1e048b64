#include "safedock/learning/nn/text_io.h"

#include <algorithm>
#include <charconv>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

namespace safedock::nn::detail {

void WriteExactDouble(std::ostream& os, double x) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), x, std::chars_format::hex);
  os.write(buffer, result.ptr - buffer);
}

void TokenReader::Fail(const std::string& message) const {
  throw std::runtime_error(format_ + "::Read: " + message);
}

std::string TokenReader::Next(const char* what) {
  std::string token;
  if (!(is_ >> token)) Fail(std::string("truncated stream (ended before ") + what + ")");
  // Write ends every token with whitespace: a token that runs into the end of the
  // stream may have been cut.
  if (is_.eof()) Fail(std::string("truncated stream (ended inside ") + what + ")");
  return token;
}

void TokenReader::Expect(const std::string& keyword) {
  const std::string token = Next(keyword.c_str());
  if (token != keyword) Fail("expected '" + keyword + "', found '" + token + "'");
}

std::int64_t TokenReader::NextInteger(const char* what) {
  const std::string token = Next(what);
  std::int64_t value = 0;
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  if (result.ec != std::errc() || result.ptr != token.data() + token.size()) {
    Fail(std::string("bad ") + what + " '" + token + "'");
  }
  return value;
}

double TokenReader::NextDouble(const char* what) {
  const std::string token = Next(what);
  double value = 0.0;
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value, std::chars_format::hex);
  if (result.ec != std::errc() || result.ptr != token.data() + token.size()) {
    Fail(std::string("bad ") + what + " '" + token + "'");
  }
  return value;
}

void TokenReader::NextDoubles(const char* what, Eigen::Ref<Eigen::VectorXd> x) {
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = NextDouble(what);
}

Eigen::VectorXd TokenReader::NextDoubleVector(const char* what, std::int64_t count) {
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(std::clamp<std::int64_t>(count, 0, 4096)));
  for (std::int64_t i = 0; i < count; ++i) values.push_back(NextDouble(what));
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

void TokenReader::ExpectEnd() {
  std::string token;
  if (!(is_ >> token)) Fail("truncated stream (ended before 'end')");
  if (token != "end") {
    if (is_.eof()) Fail("truncated stream (ended inside 'end')");
    Fail("expected 'end', found '" + token + "'");
  }
}

}  // namespace safedock::nn::detail
