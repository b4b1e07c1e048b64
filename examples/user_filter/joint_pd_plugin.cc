// The worked filter as a shared library for Python: loading it registers "joint_pd"
// in the process's registry (safedock.load_filters(path), docs/python.md).
#include "joint_pd_filter.h"

namespace {
const bool registered = (safedock::example::RegisterJointPdFilter(), true);
}  // namespace
