#include "safedock/common/format.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace safedock {

namespace {

template <class... Args>
std::string ToChars(double value, Args... args) {
  char buffer[400];  // %.17f of 1.8e308 needs 327 characters
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value, args...);
  if (ec != std::errc()) throw std::logic_error("safedock number formatting: std::to_chars failed");
  return std::string(buffer, end);
}

}  // namespace

std::string FormatDouble(double value) { return ToChars(value); }

std::string FormatYamlDouble(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  std::string text = ToChars(value);
  const auto e = text.find('e');
  if (text.find('.') == std::string::npos) text.insert(e == std::string::npos ? text.size() : e, ".0");
  return text;
}

std::string FormatJsonNumber(double value) { return std::isfinite(value) ? ToChars(value) : "null"; }

std::string FormatForMessage(double value, int significant) {
  if (significant < 1 || significant > 17) throw std::invalid_argument("FormatForMessage: significant must be 1..17");
  return ToChars(value, std::chars_format::general, significant);
}

std::string FormatFixed(double value, int decimals, bool trim_zeros) {
  if (decimals < 0 || decimals > 17) throw std::invalid_argument("FormatFixed: decimals must be 0..17");
  std::string text = ToChars(value, std::chars_format::fixed, decimals);
  if (trim_zeros && text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  return text;
}

}  // namespace safedock
