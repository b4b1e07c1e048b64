#pragma once
/// @file
/// Checkpoint: named text sections saved as one versioned, checksummed file.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace safedock::rl {

/// An ordered set of named sections (arbitrary bytes, usually the text a component's
/// Write produced) of one kind of checkpoint (e.g. "ppo-trainer"), serialized as one
/// file that is refused whole if it is truncated, corrupted or of another version:
///
///     safedock-checkpoint 1
///     kind <kind>
///     sections <N>
///     section <name> <payload bytes>      (N times, in order:)
///     <payload>\n
///     crc32 <8 lowercase hex digits>      CRC-32 of every byte before this line
///     end
///
/// Kinds and section names are non-empty and contain no whitespace or control
/// characters. The format is exact: Parse(Serialize()) gives the same sections and
/// serializes to the same bytes.
class Checkpoint {
 public:
  /// An empty checkpoint of `kind`; throws std::invalid_argument for an empty kind or
  /// one with whitespace or control characters.
  explicit Checkpoint(std::string kind);

  /// The kind, e.g. "ppo-trainer".
  const std::string& kind() const { return kind_; }
  /// Where the checkpoint came from (the path of Load, the source of Parse), for
  /// messages; "(in memory)" for one built with Add.
  const std::string& source() const { return source_; }

  /// Appends section `name` holding `payload`; throws std::invalid_argument for a
  /// duplicate name or one that is empty or has whitespace or control characters.
  void Add(std::string name, std::string payload);
  /// Whether there is a section `name`.
  bool Has(std::string_view name) const;
  /// The payload of section `name`; throws std::runtime_error
  /// "checkpoint '<source>': no section '<name>'" if there is none.
  const std::string& Get(std::string_view name) const;
  /// The section names in order.
  std::vector<std::string> SectionNames() const;
  /// Throws std::runtime_error "checkpoint '<source>' is a '<kind>' checkpoint,
  /// expected '<expected>'" unless kind() == expected.
  void RequireKind(std::string_view expected) const;

  /// The file's bytes (format above; independent of the locale).
  std::string Serialize() const;
  /// Reads what Serialize wrote. Throws std::runtime_error naming `source` and the
  /// reason: not a safedock checkpoint, an unsupported version, truncated, a checksum
  /// mismatch (both values), a malformed line, or bytes after "end".
  static Checkpoint Parse(const std::string& bytes, const std::string& source);
  /// Reads and parses the file `path`; throws std::runtime_error naming the path if it
  /// cannot be read, or as Parse.
  static Checkpoint Load(const std::string& path);
  /// Writes Serialize() to `path` atomically (WriteFileAtomically: temporary file,
  /// fsync, rename, fsync of the folder); throws std::runtime_error on failure.
  void Save(const std::string& path) const;

  /// The format version this build writes and reads.
  static constexpr int kVersion = 1;

 private:
  std::string kind_;
  std::string source_ = "(in memory)";
  std::vector<std::pair<std::string, std::string>> sections_;
};

}  // namespace safedock::rl
