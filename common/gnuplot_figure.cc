#include "safedock/common/gnuplot_figure.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "safedock/common/atomic_file.h"

namespace safedock {

namespace {

// The files the script's "set output '...'" lines name (GnuplotQuote undone).
std::vector<std::string> OutputsOf(const std::string& script) {
  const std::string key = "set output '";
  std::vector<std::string> paths;
  std::istringstream lines(script);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(key, 0) != 0 || line.size() <= key.size() || line.back() != '\'') continue;
    std::string path;
    for (std::size_t i = key.size(); i + 1 < line.size(); ++i) {
      path += line[i];
      if (line[i] == '\'') ++i;  // '' is one quote
    }
    paths.push_back(path);
  }
  return paths;
}

// gnuplot exits 0 when it could not write its figure (a full disk), leaving a cut
// PNG: a figure counts when the file ends with the PNG end chunk (IEND).
void RequireWholePng(const std::string& path, const std::string& what) {
  static constexpr unsigned char kEnd[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : -1;
  char tail[12] = {};
  if (size >= 12) {
    in.seekg(size - 12);
    in.read(tail, 12);
  }
  if (size < 12 || !in || std::memcmp(tail, kEnd, 12) != 0) {
    throw std::runtime_error("gnuplot did not write the whole figure '" + path + "' while drawing " + what + " (" +
                             (size < 0 ? std::string("no file") : std::to_string(size) + " bytes without a PNG end") +
                             "): is the disk full?");
  }
}

}  // namespace

void RunGnuplot(const std::string& script, const std::string& what) {
  std::string tmpl = "/tmp/safedock-plot-XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw std::runtime_error("cannot create a temporary gnuplot script for " + what);
  ::close(fd);
  const std::string path(name.data());
  WriteFileAtomically(path, script);
  const std::string command = "gnuplot '" + path + "' 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    ::unlink(path.c_str());
    throw std::runtime_error("cannot run gnuplot for " + what);
  }
  std::string output;
  std::array<char, 512> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = ::pclose(pipe);
  ::unlink(path.c_str());
  if (status != 0) {
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code == 127) {
      throw std::runtime_error("gnuplot was not found while drawing " + what +
                               "; install it with scripts/install-deps.sh (package gnuplot-nox)");
    }
    throw std::runtime_error("gnuplot failed (exit " + std::to_string(code) + ") while drawing " + what + ":\n" + output);
  }
  for (const std::string& figure : OutputsOf(script)) {
    if (figure.size() > 4 && figure.compare(figure.size() - 4, 4, ".png") == 0) RequireWholePng(figure, what);
  }
}

std::string GnuplotQuote(const std::string& text) {
  std::string q = "'";
  for (char c : text) {
    if (c == '\'') q += "''";
    else q += c;
  }
  return q + "'";
}

}  // namespace safedock
