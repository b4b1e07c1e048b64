// The extension `safedock._safedock`; the package safedock/__init__.py re-exports it
// with the Gymnasium-shaped environments (docs/python.md).
#include <pybind11/pybind11.h>

#include "bindings.h"

PYBIND11_MODULE(_safedock, m) {
  m.doc() = "safedock: satellite docking with a funnel controller and safe RL (C++ core, see docs/python.md)";
  m.attr("__version__") = SAFEDOCK_VERSION_STRING;
  safedock::python::BindScenario(m);
  safedock::python::BindPolicies(m);
  safedock::python::BindEnvironments(m);
  safedock::python::BindEpisodes(m);
  safedock::python::BindDiagrams(m);
  safedock::python::BindBlocks(m);
#ifdef SAFEDOCK_PYTHON_PLANNING
  safedock::python::BindPlanning(m);
#endif
}
