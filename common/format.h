#pragma once
/// @file
/// Number formatting: the one place safedock turns doubles into text, for files
/// that must read back exactly (CSV, YAML, JSON) and for human messages.

#include <string>

namespace safedock {

/// The shortest text that reads back as exactly `value` (std::to_chars' round-trip
/// form): "0.1", "60", "1e-06"; "inf", "-inf", "nan" for non-finite values. For CSV
/// cells and messages that quote a value exactly.
std::string FormatDouble(double value);

/// FormatDouble as a YAML float that every YAML reader (PyYAML too) reads as a float
/// equal to `value`: always with a '.' ("60.0", "1.0e-06"), and ".inf", "-.inf",
/// ".nan" for non-finite values.
std::string FormatYamlDouble(double value);

/// FormatDouble as a JSON number, or `null` for a non-finite value (JSON has no
/// infinity or NaN; "-inf" would make the file unreadable).
std::string FormatJsonNumber(double value);

/// `value` with at most `significant` significant digits (1..17), shortest form as
/// printf's %g: "1.27", "2.5e-07", "inf". For derived quantities in messages.
std::string FormatForMessage(double value, int significant = 6);

/// `value` with `decimals` digits after the point (0..17), as printf's %.Nf, and
/// trailing zeros (and a bare '.') dropped if `trim_zeros`: "0.250" or "0.25".
/// For tables and progress lines.
std::string FormatFixed(double value, int decimals, bool trim_zeros = false);

}  // namespace safedock
