#include "safedock/systems/primitives/running_maximum_sink.h"

#include <limits>

namespace safedock {

RunningMaximumSink::RunningMaximumSink(int size, std::string name) : LeafSystem(std::move(name)) {
  const InputPort& u = DeclareVectorInputPort("u", size);
  Record empty{Eigen::VectorXd::Constant(size, -std::numeric_limits<double>::infinity()),
               Eigen::VectorXd::Constant(size, std::numeric_limits<double>::quiet_NaN())};
  record_ = DeclareScratch(empty);
  DeclarePerStepPublishEvent([this, &u](const Context& c) {
    Record& r = c.get_scratch<Record>(record_);
    const Eigen::VectorXd& value = u.Eval(c);
    for (Eigen::Index i = 0; i < value.size(); ++i) {
      if (value[i] > r.maximum[i]) {
        r.maximum[i] = value[i];
        r.time[i] = c.get_time();
      }
    }
  });
}

const RunningMaximumSink::Record& RunningMaximumSink::GetRecord(const Context& context) const {
  ValidateContext(context);
  return context.get_scratch<Record>(record_);
}

}  // namespace safedock
