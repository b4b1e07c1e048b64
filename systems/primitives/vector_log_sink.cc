#include "safedock/systems/primitives/vector_log_sink.h"

#include <stdexcept>

#include "safedock/common/atomic_file.h"
#include "safedock/common/csv.h"

namespace safedock {

void VectorLog::Add(double t, const Eigen::Ref<const Eigen::VectorXd>& value) {
  if (value.size() != size_) {
    throw std::invalid_argument("VectorLog::Add: got " + std::to_string(value.size()) + " values, expected " +
                                std::to_string(size_));
  }
  times_.push_back(t);
  values_.insert(values_.end(), value.data(), value.data() + size_);
}

void VectorLog::Reserve(int samples) {
  times_.reserve(samples);
  values_.reserve(static_cast<size_t>(samples) * size_);
}

void VectorLog::Clear() {
  times_.clear();
  values_.clear();
}

std::string VectorLog::ToCsv(const std::vector<std::string>& names) const {
  if (!names.empty() && static_cast<int>(names.size()) != size_) {
    throw std::invalid_argument("VectorLog::ToCsv: got " + std::to_string(names.size()) + " column names for " +
                                std::to_string(size_) + " values");
  }
  std::string out = "t";
  for (int j = 0; j < size_; ++j) out += "," + (names.empty() ? "x" + std::to_string(j) : names[j]);
  out += "\n";
  for (int i = 0; i < num_samples(); ++i) {
    out += FormatDouble(times_[i]);
    for (int j = 0; j < size_; ++j) out += "," + FormatDouble(values_[static_cast<size_t>(i) * size_ + j]);
    out += "\n";
  }
  return out;
}

void VectorLog::WriteCsv(const std::string& path, const std::vector<std::string>& names) const {
  WriteFileAtomically(path, ToCsv(names));
}

VectorLogSink::VectorLogSink(int size, double publish_period, std::string name) : LeafSystem(std::move(name)) {
  const InputPort& u = DeclareVectorInputPort("u", size);
  log_ = DeclareScratch(VectorLog(size));
  auto record = [this, &u](const Context& c) { c.get_scratch<VectorLog>(log_).Add(c.get_time(), u.Eval(c)); };
  if (publish_period > 0.0) {
    DeclarePeriodicPublishEvent(publish_period, 0.0, record);
  } else if (publish_period == 0.0) {
    DeclarePerStepPublishEvent(record);
  } else {
    throw std::invalid_argument("VectorLogSink: publish_period must be >= 0");
  }
}

const VectorLog& VectorLogSink::GetLog(const Context& context) const {
  ValidateContext(context);
  return context.get_scratch<VectorLog>(log_);
}

VectorLog& VectorLogSink::GetMutableLog(Context* context) const {
  ValidateContext(*context);
  return context->get_scratch<VectorLog>(log_);
}

}  // namespace safedock
