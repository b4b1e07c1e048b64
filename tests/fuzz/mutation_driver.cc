// The deterministic mutation driver: a main() for a fuzz target when libFuzzer is
// not there (a g++ build). It runs every file of the corpus folders through the
// target's LLVMFuzzerTestOneInput, then a fixed number of mutations of them drawn
// from a fixed seed (bit flips, byte inserts and deletes, chunk copies, splices of
// two files, line deletes and copies, YAML tokens, numbers replaced by extreme ones),
// so the same build runs the same inputs every time.
//
//   <target>_driver [--mutations N] [--seed S] [--timeout SECONDS] CORPUS_DIR...
//
// A finding (a crash, a sanitizer report, an exception the target let out, an input
// that runs longer than the timeout) ends the run with a non-zero exit; the input it
// died on is left in ./<target>-crash-<pid> (written before each run, removed after).
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "tests/fuzz/fuzz_target.h"

namespace {

struct Input {
  std::string name;   // the corpus file, or what mutated it
  std::string bytes;
};

// What the signal handler reports: set before each input runs.
char g_current[512] = "";
char g_crash_path[512] = "";

void WriteStderr(const char* s) {
  const ssize_t ignored = ::write(STDERR_FILENO, s, std::strlen(s));
  (void)ignored;
}

const char* SignalName(int signal) {
  switch (signal) {
    case SIGALRM: return "timeout (a hang)";
    case SIGSEGV: return "segmentation fault";
    case SIGABRT: return "abort";
    case SIGFPE: return "floating-point exception";
    case SIGBUS: return "bus error";
    default: return "fatal signal";
  }
}

extern "C" void OnFatalSignal(int signal) {
  WriteStderr("mutation driver: ");
  WriteStderr(SignalName(signal));
  WriteStderr(" on input ");
  WriteStderr(g_current);
  WriteStderr("; the input is in ");
  WriteStderr(g_crash_path);
  WriteStderr("\n");
  ::_exit(1);
}

std::vector<Input> ReadCorpus(const std::vector<std::string>& folders) {
  std::vector<Input> corpus;
  for (const auto& folder : folders) {
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      if (!entry.is_regular_file()) continue;
      std::ifstream in(entry.path(), std::ios::binary);
      std::ostringstream bytes;
      bytes << in.rdbuf();
      corpus.push_back({entry.path().filename().string(), bytes.str()});
    }
  }
  std::sort(corpus.begin(), corpus.end(), [](const Input& a, const Input& b) { return a.name < b.name; });
  return corpus;
}

// Mutations of corpus inputs, all drawn from one fixed-seed generator.
class Mutator {
 public:
  Mutator(const std::vector<Input>& corpus, std::uint64_t seed) : corpus_(corpus), rng_(seed) {}

  /// A copy of `input` with one to three mutations; `how` names them.
  std::string Mutate(std::string bytes, std::string* how) {
    const int count = 1 + static_cast<int>(Below(3));
    for (int i = 0; i < count; ++i) {
      *how += (i ? "+" : "");
      MutateOnce(&bytes, how);
      if (bytes.size() > kMaxSize) bytes.resize(kMaxSize);
    }
    return bytes;
  }

 private:
  static constexpr size_t kMaxSize = 1 << 16;

  std::uint64_t Below(std::uint64_t n) { return n == 0 ? 0 : rng_() % n; }
  size_t Position(const std::string& s) { return static_cast<size_t>(Below(s.size() + 1)); }

  void MutateOnce(std::string* s, std::string* how) {
    switch (Below(9)) {
      case 0: FlipBit(s), *how += "flip"; break;
      case 1: s->insert(Position(*s), 1, static_cast<char>(Below(256))), *how += "insert"; break;
      case 2: DeleteBytes(s), *how += "delete"; break;
      case 3: CopyChunk(s), *how += "copy"; break;
      case 4: Splice(s), *how += "splice"; break;
      case 5: DeleteOrCopyLine(s, Below(2) == 0), *how += "line"; break;
      case 6: s->insert(Position(*s), std::string(kTokens[Below(std::size(kTokens))])), *how += "token"; break;
      default: ReplaceNumber(s), *how += "number"; break;
    }
  }

  void FlipBit(std::string* s) {
    if (s->empty()) return;
    (*s)[Below(s->size())] ^= static_cast<char>(1 << Below(8));
  }

  void DeleteBytes(std::string* s) {
    if (s->empty()) return;
    const size_t at = static_cast<size_t>(Below(s->size()));
    s->erase(at, 1 + static_cast<size_t>(Below(std::min<size_t>(16, s->size() - at))));
  }

  void CopyChunk(std::string* s) {
    if (s->empty()) return;
    const size_t from = static_cast<size_t>(Below(s->size()));
    const std::string chunk = s->substr(from, 1 + static_cast<size_t>(Below(64)));
    s->insert(Position(*s), chunk);
  }

  // The head of `s` and the tail of another corpus input.
  void Splice(std::string* s) {
    const std::string& other = corpus_[Below(corpus_.size())].bytes;
    *s = s->substr(0, Position(*s)) + other.substr(static_cast<size_t>(Below(other.size() + 1)));
  }

  void DeleteOrCopyLine(std::string* s, bool remove) {
    const size_t begin = s->rfind('\n', Position(*s));
    const size_t start = begin == std::string::npos ? 0 : begin + 1;
    const size_t end = s->find('\n', start);
    const size_t length = (end == std::string::npos ? s->size() : end + 1) - start;
    if (remove) s->erase(start, length);
    else s->insert(start, s->substr(start, length));
  }

  // One number of `s` (a run of digits, signs, dots and exponents) becomes an extreme one.
  void ReplaceNumber(std::string* s) {
    auto is_number_char = [](char c) { return (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e'; };
    std::vector<std::pair<size_t, size_t>> numbers;
    for (size_t i = 0; i < s->size();) {
      size_t j = i;
      while (j < s->size() && is_number_char((*s)[j])) ++j;
      if (j > i && std::any_of(s->begin() + static_cast<long>(i), s->begin() + static_cast<long>(j),
                               [](char c) { return c >= '0' && c <= '9'; })) {
        numbers.emplace_back(i, j - i);
      }
      i = j > i ? j : i + 1;
    }
    const char* value = kNumbers[Below(std::size(kNumbers))];
    if (numbers.empty()) {
      s->insert(Position(*s), value);
      return;
    }
    const auto [at, length] = numbers[Below(numbers.size())];
    s->replace(at, length, value);
  }

  static constexpr std::string_view kTokens[] = {
      "\n", " ", ":", ": ", "- ", "[", "]", "{", "}", ",", "#", "'", "\"", "\t", "\r\n", {"\0", 1}, "&a ", "*a",
      "!!str ", "<<: ", "? ", "|\n", ">\n", "~", "null", "[]", "{}", "\n  ", "...\n", "---\n", "\xff"};
  static constexpr const char* kNumbers[] = {
      "0", "-0", "1", "-1", "1e308", "-1e308", "1e309", "4.9e-324", "1e-320", "nan", ".nan", "inf", "-.inf", ".inf",
      "0x1p-1074", "2147483647", "2147483648", "-2147483649", "4294967296", "9223372036854775807",
      "-9223372036854775808", "18446744073709551615", "18446744073709551616", "99999999999999999999999",
      "16777216", "65536", "1000000", "0.1", "1e-9", "00", "1.", ".5", "+1", "1e", "--1"};

  const std::vector<Input>& corpus_;
  std::mt19937_64 rng_;
};

// Runs one input through the target; a finding does not return.
void Run(const Input& input, int timeout_seconds) {
  std::snprintf(g_current, sizeof g_current, "'%s' (%zu bytes)", input.name.c_str(), input.bytes.size());
  {
    std::ofstream out(g_crash_path, std::ios::binary | std::ios::trunc);
    out << input.bytes;
  }
  ::alarm(static_cast<unsigned>(timeout_seconds));
  try {
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(input.bytes.data()), input.bytes.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mutation driver: the target let out an exception on input %s: %s; the input is in %s\n",
                 g_current, e.what(), g_crash_path);
    std::exit(1);
  } catch (...) {
    std::fprintf(stderr, "mutation driver: the target let out a non-standard exception on input %s; the input is in %s\n",
                 g_current, g_crash_path);
    std::exit(1);
  }
  ::alarm(0);
}

struct Options {
  long mutations = 2000;
  std::uint64_t seed = 1;
  int timeout_seconds = 20;
  std::vector<std::string> folders;
};

Options ParseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--mutations" && has_value) o.mutations = std::stol(argv[++i]);
    else if (arg == "--seed" && has_value) o.seed = std::stoull(argv[++i]);
    else if (arg == "--timeout" && has_value) o.timeout_seconds = std::stoi(argv[++i]);
    else if (!arg.empty() && arg[0] != '-') o.folders.push_back(arg);
    else throw std::invalid_argument("unknown argument '" + arg + "'");
  }
  if (o.folders.empty()) throw std::invalid_argument("no corpus folder given");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  std::vector<Input> corpus;
  try {
    options = ParseOptions(argc, argv);
    corpus = ReadCorpus(options.folders);
    if (corpus.empty()) throw std::invalid_argument("the corpus folders hold no file");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mutation driver: %s\nusage: %s [--mutations N] [--seed S] [--timeout SECONDS] CORPUS_DIR...\n",
                 e.what(), argv[0]);
    return 2;
  }
  const std::string target = std::filesystem::path(argv[0]).filename().string();
  std::snprintf(g_crash_path, sizeof g_crash_path, "%s-crash-%d", target.c_str(), static_cast<int>(::getpid()));
  for (const int s : {SIGSEGV, SIGABRT, SIGFPE, SIGBUS, SIGILL, SIGALRM}) ::signal(s, OnFatalSignal);

  const auto start = std::chrono::steady_clock::now();
  for (const Input& input : corpus) Run(input, options.timeout_seconds);
  Mutator mutator(corpus, options.seed);
  for (long i = 0; i < options.mutations; ++i) {
    const Input& parent = corpus[static_cast<size_t>(i) % corpus.size()];
    std::string how = "mutation " + std::to_string(i) + " of '" + parent.name + "': ";
    std::string bytes = mutator.Mutate(parent.bytes, &how);
    Run({std::move(how), std::move(bytes)}, options.timeout_seconds);
  }
  std::filesystem::remove(g_crash_path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("mutation driver: %s: %zu corpus inputs and %ld mutations (seed %llu), no finding, %.1f s\n",
              target.c_str(), corpus.size(), options.mutations, static_cast<unsigned long long>(options.seed), seconds);
  return 0;
}
