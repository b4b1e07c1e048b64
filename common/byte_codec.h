#pragma once
/// @file
/// ByteWriter and ByteReader: values as exact little-endian bytes, for what processes exchange.

#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace safedock {

/// Appends fixed-width little-endian fields to a byte string, byte by byte (so the
/// host's byte order does not matter); doubles as their 64 bits (NaN payloads and
/// signed zeros kept), strings and vectors with their lengths.
class ByteWriter {
 public:
  /// An unsigned 64-bit field.
  void U64(std::uint64_t v) {
    for (int b = 0; b < 8; ++b) out_.push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
  }
  /// A signed 64-bit field (two's complement).
  void I64(std::int64_t v) { U64(static_cast<std::uint64_t>(v)); }
  /// A double, bit for bit.
  void F64(double v) { U64(std::bit_cast<std::uint64_t>(v)); }
  /// A flag (0 or 1).
  void Bool(bool v) { U64(v ? 1 : 0); }
  /// A string: its length, then its bytes.
  void Str(std::string_view s) {
    U64(s.size());
    out_ += s;
  }
  /// `n` doubles from `data`, without a length (the reader knows it).
  void F64Array(const double* data, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) F64(data[k]);
  }
  /// A vector of doubles: its length, then the values.
  void F64s(const std::vector<double>& v) {
    U64(v.size());
    F64Array(v.data(), v.size());
  }
  /// The bytes written so far (the writer is left empty).
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

/// Reads what a ByteWriter wrote, checking every length against the bytes left.
/// Failures throw std::invalid_argument naming `what` (the format) and the offset.
class ByteReader {
 public:
  /// Over `in` (not copied: it must outlive the reader); `what` names the format in errors.
  ByteReader(std::string_view in, std::string what) : in_(in), what_(std::move(what)) {}
  std::uint64_t U64() {
    Need(8, "a number");
    std::uint64_t v = 0;
    for (int b = 0; b < 8; ++b) v |= std::uint64_t(static_cast<unsigned char>(in_[at_ + b])) << (8 * b);
    at_ += 8;
    return v;
  }
  std::int64_t I64() { return static_cast<std::int64_t>(U64()); }
  double F64() { return std::bit_cast<double>(U64()); }
  bool Bool() {
    const std::uint64_t v = U64();
    if (v > 1) Fail("a flag is " + std::to_string(v));
    return v == 1;
  }
  std::string Str() {
    const std::uint64_t n = U64();
    Need(n, "a string");
    std::string s(in_.substr(at_, n));
    at_ += n;
    return s;
  }
  /// `n` doubles into `data`.
  void F64Array(double* data, std::size_t n) {
    if (n > (in_.size() - at_) / 8) Fail("truncated an array");
    for (std::size_t k = 0; k < n; ++k) data[k] = F64();
  }
  std::vector<double> F64s() {
    const std::uint64_t n = U64();
    if (n > (in_.size() - at_) / 8) Fail("truncated a vector");
    std::vector<double> v(n);
    F64Array(v.data(), v.size());
    return v;
  }
  /// A count read as U64, refused above `limit`.
  std::size_t Count(std::uint64_t limit, const char* of) {
    const std::uint64_t n = U64();
    if (n > limit) Fail("a count of " + std::to_string(n) + " " + of + " (at most " + std::to_string(limit) + ")");
    return static_cast<std::size_t>(n);
  }
  /// Throws unless every byte has been read.
  void End() const {
    if (at_ != in_.size()) Fail(std::to_string(in_.size() - at_) + " trailing bytes");
  }
  /// Throws std::invalid_argument: "<what>: <why> at byte <offset> of <size>".
  [[noreturn]] void Fail(const std::string& why) const {
    throw std::invalid_argument(what_ + ": " + why + " at byte " + std::to_string(at_) + " of " +
                                std::to_string(in_.size()));
  }

 private:
  void Need(std::uint64_t n, const char* what) const {
    if (n > in_.size() - at_ || n > (std::uint64_t(1) << 60)) Fail(std::string("truncated ") + what);
  }
  std::string_view in_;
  std::string what_;
  std::size_t at_ = 0;
};

}  // namespace safedock
