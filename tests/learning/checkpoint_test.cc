#include "safedock/learning/rl/checkpoint.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/support/temp_folder.h"

namespace safedock::rl {
namespace {

namespace fs = std::filesystem;

// The checkpoint of kExpected.
Checkpoint Small() {
  Checkpoint c("ppo-trainer");
  c.Add("policy", "w 1 2\n");
  c.Add("empty", "");
  return c;
}

// Written by hand from the format; the checksum is Python's zlib.crc32 of every line
// before it.
const std::string kExpected =
    "safedock-checkpoint 1\n"
    "kind ppo-trainer\n"
    "sections 2\n"
    "section policy 6\n"
    "w 1 2\n"
    "\n"
    "section empty 0\n"
    "\n"
    "crc32 dcbe2284\n"
    "end\n";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

// What Parse throws for `bytes` ("" if it accepts them).
std::string ParseError(const std::string& bytes) {
  try {
    Checkpoint::Parse(bytes, "test.ckpt");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

using testing::ReadAll;
// A fresh folder for this test's files.
struct TempFolder : testing::TempFolder {
  TempFolder() : testing::TempFolder("safedock_checkpoint_test") {}
};

TEST_CASE("Checkpoint serializes to the documented bytes") {
  const Checkpoint c = Small();
  CHECK(c.kind() == "ppo-trainer");
  CHECK(c.SectionNames() == std::vector<std::string>{"policy", "empty"});
  CHECK(c.Serialize() == kExpected);
  const Checkpoint back = Checkpoint::Parse(kExpected, "small.ckpt");
  CHECK(back.source() == "small.ckpt");
  CHECK(back.kind() == "ppo-trainer");
  CHECK(back.SectionNames() == std::vector<std::string>{"policy", "empty"});
  CHECK(back.Get("policy") == "w 1 2\n");
  CHECK(back.Has("empty"));
  CHECK(back.Get("empty").empty());
}

TEST_CASE("Checkpoint round-trips any payload bit for bit, in order") {
  Checkpoint c("round-trip");
  std::string all_bytes;
  for (int b = 0; b < 256; ++b) all_bytes += static_cast<char>(b);
  c.Add("binary", all_bytes + all_bytes);
  c.Add("newlines", "\n\nline\r\n\n");
  c.Add("looks_like_the_format", "section x 3\ncrc32 00000000\nend\n");
  c.Add("no_final_newline", "abc");
  c.Add("empty", "");
  std::mt19937_64 rng(3);
  std::vector<std::string> names = c.SectionNames();
  for (int i = 0; i < 200; ++i) {
    std::string payload(rng() % 300, '\0');
    for (char& ch : payload) ch = static_cast<char>(rng() & 0xFF);
    names.push_back("s" + std::to_string(i) + "/\xc3\xa9");  // UTF-8 and punctuation are allowed in names
    c.Add(names.back(), payload);
  }
  const std::string bytes = c.Serialize();
  const Checkpoint back = Checkpoint::Parse(bytes, "memory");
  CHECK(back.kind() == "round-trip");
  REQUIRE(back.SectionNames() == names);
  for (const std::string& name : names) CHECK(back.Get(name) == c.Get(name));
  CHECK(back.Serialize() == bytes);
  CHECK(Checkpoint::Parse(Checkpoint("nothing").Serialize(), "m").SectionNames().empty());
}

TEST_CASE("Checkpoint refuses bad names and reports a missing section or a wrong kind") {
  CHECK_THROWS_AS(Checkpoint(""), std::invalid_argument);
  CHECK_THROWS_AS(Checkpoint("ppo trainer"), std::invalid_argument);
  Checkpoint c("ppo-trainer");
  c.Add("policy", "1");
  CHECK_THROWS_WITH(c.Add("policy", "2"), Catch::Contains("duplicate section 'policy'"));
  CHECK_THROWS_AS(c.Add("policy", "2"), std::invalid_argument);
  for (const char* bad : {"", "a b", "a\tb", "a\n", "\rb", "a\x7f"}) {
    INFO("name '" << bad << "'");
    CHECK_THROWS_AS(c.Add(bad, "x"), std::invalid_argument);
  }
  CHECK(c.SectionNames() == std::vector<std::string>{"policy"});
  CHECK_FALSE(c.Has("value"));
  CHECK_THROWS_WITH(c.Get("value"), Catch::StartsWith("checkpoint '(in memory)': no section 'value'"));
  const Checkpoint parsed = Checkpoint::Parse(c.Serialize(), "runs/a.ckpt");
  CHECK_THROWS_AS(parsed.Get("value"), std::runtime_error);
  CHECK_THROWS_WITH(parsed.Get("value"), Catch::StartsWith("checkpoint 'runs/a.ckpt': no section 'value'"));
  CHECK_NOTHROW(parsed.RequireKind("ppo-trainer"));
  CHECK_THROWS_WITH(parsed.RequireKind("evaluator"),
                    "checkpoint 'runs/a.ckpt' is a 'ppo-trainer' checkpoint, expected 'evaluator'");
}

TEST_CASE("Checkpoint refuses every truncation of a file") {
  const std::string bytes = Small().Serialize();
  for (size_t n = 0; n < bytes.size(); ++n) {
    INFO("prefix of " << n << " of " << bytes.size() << " bytes");
    const std::string error = ParseError(bytes.substr(0, n));
    CHECK_THAT(error, Catch::StartsWith("checkpoint 'test.ckpt': truncated"));
  }
  CHECK(ParseError(bytes).empty());
}

TEST_CASE("Checkpoint refuses every single-bit flip of a file") {
  const std::string bytes = Small().Serialize();
  int accepted = 0;
  for (size_t i = 0; i < bytes.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string flipped = bytes;
      flipped[i] = static_cast<char>(flipped[i] ^ (1 << bit));
      const std::string error = ParseError(flipped);
      if (error.empty()) {
        ++accepted;
        UNSCOPED_INFO("accepted a flip of bit " << bit << " of byte " << i);
      } else if (error.rfind("checkpoint 'test.ckpt': ", 0) != 0) {
        FAIL("the error does not name the source: " << error);
      }
    }
  }
  CHECK(accepted == 0);
  // A flip in a payload is caught by the checksum, and both values are named.
  std::string corrupted = kExpected;
  corrupted[kExpected.find("w 1 2")] = 'v';  // zlib.crc32 of the changed lines: 5d9b47a3
  CHECK(ParseError(corrupted) ==
        "checkpoint 'test.ckpt': checksum mismatch: the file says crc32 dcbe2284, its contents have "
        "5d9b47a3 (corrupted)");
}

TEST_CASE("Checkpoint refuses foreign files, other versions, malformed lines and trailing bytes") {
  CHECK_THAT(ParseError("safedock-mlp 1\n2 tanh\nend\n"), Catch::Contains("'test.ckpt': not a safedock checkpoint"));
  CHECK_THAT(ParseError("hello"), Catch::Contains("not a safedock checkpoint"));
  CHECK_THAT(ParseError("\n"), Catch::Contains("not a safedock checkpoint"));
  CHECK_THAT(ParseError(Replace(kExpected, "safedock-checkpoint 1", "safedock-checkpoint 2")),
             Catch::Contains("unsupported version 2 (this build reads version 1)"));
  CHECK_THAT(ParseError(Replace(kExpected, "safedock-checkpoint 1", "safedock-checkpoint 10")),
             Catch::Contains("unsupported version 10"));
  CHECK_THAT(ParseError(kExpected + "x"), Catch::Contains("1 bytes of trailing garbage after 'end'"));
  CHECK_THAT(ParseError(kExpected + kExpected), Catch::Contains("trailing garbage"));
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"safedock-checkpoint 1", "safedock-checkpoint  1"},
           {"safedock-checkpoint 1", "safedock-checkpoint 01"},
           {"safedock-checkpoint 1", "safedock-checkpoint 1 x"},
           {"safedock-checkpoint 1", "safedock-checkpoint +1"},
           {"kind ppo-trainer", "kind"},
           {"kind ppo-trainer", "kinds ppo-trainer"},
           {"sections 2", "sections two"},
           {"sections 2", "sections -2"},
           {"section policy 6", "section policy"},
           {"section policy 6", "section policy 6 7"},
           {"section policy 6", "section policy 99999999999999999999999"},
           {"section empty 0", "section policy 0"},  // a duplicate
           {"w 1 2\n\n", "w 1 2\nX"},                 // no newline after the payload
           {"crc32 dcbe2284", "crc32 DCBE2284"},
           {"crc32 dcbe2284", "crc32 dcbe228"},
           {"crc32 dcbe2284", "crc 32 dcbe2284"},
           {"end\n", "fin\n"}}) {
    INFO(from << " -> " << to);
    const std::string error = ParseError(Replace(kExpected, from, to));
    CHECK_THAT(error, Catch::StartsWith("checkpoint 'test.ckpt': malformed") ||
                          Catch::StartsWith("checkpoint 'test.ckpt': duplicate"));
  }
  // A larger length than the bytes that follow is a truncation.
  CHECK_THAT(ParseError(Replace(kExpected, "section policy 6", "section policy 600")), Catch::Contains("truncated"));
  // Windows line ends are not the format.
  CHECK_FALSE(ParseError(Replace(kExpected, "kind ppo-trainer\n", "kind ppo-trainer\r\n")).empty());
}

TEST_CASE("Checkpoint saves atomically and loads what it saved") {
  TempFolder dir;
  const std::string path = (dir.path / "trainer.ckpt").string();
  Checkpoint c = Small();
  c.Save(path);
  CHECK(ReadAll(path) == c.Serialize());
  std::vector<std::string> entries;
  for (const auto& entry : fs::directory_iterator(dir.path)) entries.push_back(entry.path().filename().string());
  CHECK(entries == std::vector<std::string>{"trainer.ckpt"});  // no temporary file left
  const Checkpoint back = Checkpoint::Load(path);
  CHECK(back.source() == path);
  CHECK(back.Serialize() == c.Serialize());
  c.Add("value", "3");
  c.Save(path);  // replaces
  CHECK(Checkpoint::Load(path).Get("value") == "3");

  const std::string missing = (dir.path / "missing.ckpt").string();
  CHECK_THROWS_WITH(Checkpoint::Load(missing), Catch::Contains("cannot read checkpoint '" + missing + "'"));
  CHECK_THROWS_WITH(Checkpoint::Load(dir.path.string()), Catch::Contains(dir.path.string()));
  CHECK_THROWS_WITH(c.Save((dir.path / "no" / "such.ckpt").string()), Catch::Contains("no/such.ckpt"));
  {
    std::ofstream out(dir.path / "cut.ckpt", std::ios::binary);
    out << kExpected.substr(0, kExpected.size() - 1);
  }
  const std::string cut = (dir.path / "cut.ckpt").string();
  CHECK_THROWS_WITH(Checkpoint::Load(cut), Catch::StartsWith("checkpoint '" + cut + "': truncated"));
}

}  // namespace
}  // namespace safedock::rl
