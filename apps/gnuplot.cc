#include "gnuplot.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "safedock/common/atomic_file.h"

namespace safedock::apps {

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
}

std::string GnuplotQuote(const std::string& text) {
  std::string q = "'";
  for (char c : text) {
    if (c == '\'') q += "''";
    else q += c;
  }
  return q + "'";
}

}  // namespace safedock::apps
