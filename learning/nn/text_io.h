#pragma once
/// @file
/// The token-level text format shared by Mlp::Write/Read and Adam::Write/Read
/// (exact hexadecimal doubles, checked reading). An implementation detail.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>

#include <Eigen/Core>

namespace safedock::nn::detail {

/// Writes `x` exactly (std::to_chars, hexadecimal) to `os`.
void WriteExactDouble(std::ostream& os, double x);

/// Reads whitespace-separated tokens of a named format ("Mlp", "Adam") and throws
/// std::runtime_error "<format>::Read: ..." on any problem; a stream that ends
/// before the "end" marker (or in the middle of a token) is reported as truncated.
class TokenReader {
 public:
  TokenReader(std::istream& is, std::string format) : is_(is), format_(std::move(format)) {}

  /// The next token; throws "truncated" at the end of the stream.
  std::string Next(const char* what);
  /// Reads a token that must equal `keyword`.
  void Expect(const std::string& keyword);
  std::int64_t NextInteger(const char* what);
  double NextDouble(const char* what);
  /// Reads x.size() doubles into x.
  void NextDoubles(const char* what, Eigen::Ref<Eigen::VectorXd> x);
  /// Reads `count` (>= 0) doubles. The storage grows with what the stream holds, so a
  /// count the stream does not back (a corrupt file's 2^31) fails as truncated
  /// instead of being allocated first.
  Eigen::VectorXd NextDoubleVector(const char* what, std::int64_t count);
  /// Reads the final "end" marker.
  void ExpectEnd();
  [[noreturn]] void Fail(const std::string& message) const;

 private:
  std::istream& is_;
  std::string format_;
};

}  // namespace safedock::nn::detail
