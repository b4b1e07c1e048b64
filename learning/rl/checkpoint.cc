#include "safedock/learning/rl/checkpoint.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "safedock/common/atomic_file.h"
#include "safedock/common/crc32.h"
#include "safedock/common/input_file.h"

namespace safedock::rl {

namespace {

constexpr std::string_view kMagic = "safedock-checkpoint";

// A kind or section name: printable, no whitespace (bytes >= 0x80 pass, so UTF-8 does).
bool IsValidName(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char ch) {
    const auto u = static_cast<unsigned char>(ch);
    return u > 0x20 && u != 0x7F;
  });
}

// `s` for a message: control bytes as \xNN, cut after 60 characters.
std::string Printable(std::string_view s) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (const char ch : s.substr(0, 60)) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7F) {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xF];
    } else {
      out += ch;
    }
  }
  if (s.size() > 60) out += "...";
  return out;
}

std::string Hex8(std::uint32_t v) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out(8, '0');
  for (int i = 7; i >= 0; --i, v >>= 4) out[static_cast<size_t>(i)] = kHex[v & 0xF];
  return out;
}

// Reads the file's lines and payloads in order; every failure names the source.
class Reader {
 public:
  Reader(const std::string& bytes, const std::string& source) : bytes_(bytes), source_(source) {}

  [[noreturn]] void Fail(const std::string& why) const {
    throw std::runtime_error("checkpoint '" + source_ + "': " + why);
  }

  size_t position() const { return pos_; }
  size_t remaining() const { return bytes_.size() - pos_; }

  // The next line without its '\n'; `what` names it for the truncation message.
  std::string_view Line(const std::string& what) {
    const size_t newline = bytes_.find('\n', pos_);
    if (newline == std::string::npos) Fail("truncated: the file ends before 'end' (expected the " + what + " line)");
    const std::string_view line(bytes_.data() + pos_, newline - pos_);
    pos_ = newline + 1;
    return line;
  }

  // A line of exactly `count` fields separated by single spaces, the first `keyword`.
  std::vector<std::string_view> Fields(std::string_view line, std::string_view keyword, size_t count,
                                       const std::string& expected) const {
    std::vector<std::string_view> fields;
    size_t start = 0;
    while (true) {
      const size_t space = line.find(' ', start);
      fields.push_back(line.substr(start, space == std::string_view::npos ? std::string_view::npos : space - start));
      if (space == std::string_view::npos) break;
      start = space + 1;
    }
    const bool empty_field = std::any_of(fields.begin(), fields.end(), [](std::string_view f) { return f.empty(); });
    if (fields.size() != count || empty_field || fields[0] != keyword) {
      Fail("malformed line '" + Printable(line) + "', expected '" + expected + "'");
    }
    return fields;
  }

  // A canonical decimal number (digits, no sign, no leading zero).
  std::uint64_t Number(std::string_view token, std::string_view line) const {
    std::uint64_t value = 0;
    const bool canonical = !token.empty() && (token.size() == 1 || token[0] != '0') &&
                           std::all_of(token.begin(), token.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (!canonical || ec != std::errc() || end != token.data() + token.size()) {
      Fail("malformed number '" + Printable(token) + "' in line '" + Printable(line) + "'");
    }
    return value;
  }

  // The next `length` bytes.
  std::string Bytes(size_t length) {
    std::string out = bytes_.substr(pos_, length);
    pos_ += length;
    return out;
  }

  // The next byte, which must exist.
  char Peek() const { return bytes_[pos_]; }
  void Skip() { ++pos_; }

 private:
  const std::string& bytes_;
  const std::string& source_;
  size_t pos_ = 0;
};

}  // namespace

Checkpoint::Checkpoint(std::string kind) : kind_(std::move(kind)) {
  if (!IsValidName(kind_)) {
    throw std::invalid_argument("Checkpoint: the kind '" + Printable(kind_) +
                                "' must be non-empty without whitespace or control characters");
  }
}

void Checkpoint::Add(std::string name, std::string payload) {
  if (!IsValidName(name)) {
    throw std::invalid_argument("Checkpoint '" + kind_ + "': the section name '" + Printable(name) +
                                "' must be non-empty without whitespace or control characters");
  }
  if (Has(name)) throw std::invalid_argument("Checkpoint '" + kind_ + "': duplicate section '" + name + "'");
  sections_.emplace_back(std::move(name), std::move(payload));
}

bool Checkpoint::Has(std::string_view name) const {
  return std::any_of(sections_.begin(), sections_.end(), [name](const auto& s) { return s.first == name; });
}

const std::string& Checkpoint::Get(std::string_view name) const {
  for (const auto& [section, payload] : sections_) {
    if (section == name) return payload;
  }
  std::string names;
  for (const auto& s : sections_) names += (names.empty() ? "" : ", ") + s.first;
  throw std::runtime_error("checkpoint '" + source_ + "': no section '" + std::string(name) + "' (it has " +
                           (names.empty() ? std::string("none") : names) + ")");
}

std::vector<std::string> Checkpoint::SectionNames() const {
  std::vector<std::string> names;
  names.reserve(sections_.size());
  for (const auto& s : sections_) names.push_back(s.first);
  return names;
}

void Checkpoint::RequireKind(std::string_view expected) const {
  if (kind_ != expected) {
    throw std::runtime_error("checkpoint '" + source_ + "' is a '" + kind_ + "' checkpoint, expected '" +
                             std::string(expected) + "'");
  }
}

std::string Checkpoint::Serialize() const {
  std::string out;
  out += std::string(kMagic) + " " + std::to_string(kVersion) + "\n";
  out += "kind " + kind_ + "\n";
  out += "sections " + std::to_string(sections_.size()) + "\n";
  for (const auto& [name, payload] : sections_) {
    out += "section " + name + " " + std::to_string(payload.size()) + "\n";
    out += payload;
    out += '\n';
  }
  const std::uint32_t crc = Crc32(out);
  out += "crc32 " + Hex8(crc) + "\nend\n";
  return out;
}

Checkpoint Checkpoint::Parse(const std::string& bytes, const std::string& source) {
  Reader in(bytes, source);
  const std::string magic = std::string(kMagic) + " ";
  if (bytes.compare(0, std::min(bytes.size(), magic.size()), magic, 0, std::min(bytes.size(), magic.size())) != 0) {
    in.Fail("not a safedock checkpoint (it does not begin with '" + std::string(kMagic) + "')");
  }
  const std::string_view header = in.Line("'" + std::string(kMagic) + " <version>'");
  const auto header_fields = in.Fields(header, kMagic, 2, std::string(kMagic) + " <version>");
  const std::uint64_t version = in.Number(header_fields[1], header);
  if (version != static_cast<std::uint64_t>(kVersion)) {
    in.Fail("unsupported version " + std::to_string(version) + " (this build reads version " +
            std::to_string(kVersion) + ")");
  }

  const std::string_view kind_line = in.Line("'kind'");
  const auto kind_fields = in.Fields(kind_line, "kind", 2, "kind <kind>");
  if (!IsValidName(kind_fields[1])) in.Fail("malformed kind '" + Printable(kind_fields[1]) + "'");
  Checkpoint checkpoint{std::string(kind_fields[1])};
  checkpoint.source_ = source;

  const std::string_view count_line = in.Line("'sections'");
  const std::uint64_t count = in.Number(in.Fields(count_line, "sections", 2, "sections <count>")[1], count_line);
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::string what = "'section' (" + std::to_string(i + 1) + " of " + std::to_string(count) + ")";
    const std::string_view line = in.Line(what);
    const auto fields = in.Fields(line, "section", 3, "section <name> <length>");
    const std::string name(fields[1]);
    if (!IsValidName(name)) in.Fail("malformed section name '" + Printable(name) + "'");
    if (checkpoint.Has(name)) in.Fail("duplicate section '" + name + "'");
    const std::uint64_t length = in.Number(fields[2], line);
    if (length >= in.remaining()) {  // the payload and its '\n'
      in.Fail("truncated: section '" + name + "' has " + std::to_string(in.remaining()) + " bytes left of its " +
              std::to_string(length) + " and a newline");
    }
    std::string payload = in.Bytes(static_cast<size_t>(length));
    if (in.Peek() != '\n') {
      in.Fail("malformed section '" + name + "': its " + std::to_string(length) +
              " bytes are not followed by a newline");
    }
    in.Skip();
    checkpoint.sections_.emplace_back(name, std::move(payload));
  }

  const size_t covered = in.position();
  const std::string_view crc_line = in.Line("'crc32'");
  const std::string_view stored = in.Fields(crc_line, "crc32", 2, "crc32 <8 lowercase hex digits>")[1];
  const bool hex = stored.size() == 8 && std::all_of(stored.begin(), stored.end(), [](char ch) {
                     return (ch >= '0' && ch <= '9') || (ch >= 'a' && ch <= 'f');
                   });
  if (!hex) in.Fail("malformed checksum '" + Printable(stored) + "', expected 8 lowercase hex digits");
  const std::string actual = Hex8(Crc32(std::string_view(bytes.data(), covered)));
  if (stored != actual) {
    in.Fail("checksum mismatch: the file says crc32 " + std::string(stored) + ", its contents have " + actual +
            " (corrupted)");
  }
  const std::string_view end_line = in.Line("'end'");
  if (end_line != "end") in.Fail("malformed line '" + Printable(end_line) + "', expected 'end'");
  if (in.remaining() != 0) in.Fail(std::to_string(in.remaining()) + " bytes of trailing garbage after 'end'");
  return checkpoint;
}

Checkpoint Checkpoint::Load(const std::string& path) {
  RequireRegularFile(path, "checkpoint");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot read checkpoint '" + path + "': " + std::strerror(errno));
  std::string bytes;
  char buffer[65536];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      throw std::runtime_error("cannot read checkpoint '" + path + "': " + reason);
    }
    if (n == 0) break;
    bytes.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  return Parse(bytes, path);
}

void Checkpoint::Save(const std::string& path) const { WriteFileAtomically(path, Serialize()); }

}  // namespace safedock::rl
