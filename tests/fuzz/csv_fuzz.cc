// Fuzz target: ReadNumericCsv (open-loop inputs, initial states, any numeric CSV).
// The reader takes a path, so the input is written to a per-process temporary file
// first. Checks: a bad table is refused with std::runtime_error or
// std::invalid_argument only; an accepted one has a row per line number, a value
// per header column, and only finite values.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "safedock/common/csv.h"
#include "tests/fuzz/fuzz_target.h"

namespace {

// The temporary file of this process (removed at exit).
const std::string& InputPath() {
  static const struct File {
    File() : path((std::filesystem::temp_directory_path() / ("safedock_csv_fuzz_" + std::to_string(::getpid()) + ".csv")).string()) {}
    ~File() { std::filesystem::remove(path); }
    std::string path;
  } file;
  return file.path;
}

void CheckAccepted(const safedock::NumericCsv& table) {
  using safedock::fuzz::Require;
  Require(table.rows.size() == table.line_numbers.size(), "a line number per row");
  for (const auto& row : table.rows) {
    Require(row.size() == table.header.size(), "a value per header column");
    for (const double v : row) Require(std::isfinite(v), "only finite values");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace safedock;
  {
    std::ofstream out(InputPath(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    fuzz::Require(static_cast<bool>(out), "the temporary file is written");
  }
  fuzz::ExpectOnlyDocumentedRejections([&] { CheckAccepted(ReadNumericCsv(InputPath())); });
  fuzz::ExpectOnlyDocumentedRejections([&] { CheckAccepted(ReadNumericCsv(InputPath(), {"t", "u1", "u2"})); });
  return 0;
}
