#include "safedock/diagrams/docking/episode_result_bytes.h"

#include <cstdint>
#include <stdexcept>

#include <Eigen/Core>

#include "safedock/common/byte_codec.h"

namespace safedock {

namespace {

// A format tag and version: bytes from another version are refused, not misread.
constexpr std::uint64_t kTag = 0x5344455231000001ULL;  // "SDER1", version 1

void WriteLog(const VectorLog& log, ByteWriter* w) {
  w->I64(log.size());
  w->F64s(log.times());
  for (int i = 0; i < log.num_samples(); ++i) {
    for (int j = 0; j < log.size(); ++j) w->F64(log.value(i)[j]);
  }
}

VectorLog ReadLog(ByteReader* r) {
  const std::int64_t size = r->I64();
  if (size < 0 || size > (1 << 20)) r->Fail("a log of " + std::to_string(size) + " columns");
  VectorLog log(static_cast<int>(size));
  const std::vector<double> times = r->F64s();
  Eigen::VectorXd value(size);
  for (double t : times) {
    for (std::int64_t j = 0; j < size; ++j) value[j] = r->F64();
    log.Add(t, value);
  }
  return log;
}

// Every field, in declaration order (docking_episode.h); a new field must be added here.
void WriteResult(const DockingEpisodeResult& x, ByteWriter* w) {
  w->U64(x.seed);
  w->F64(x.end_time);
  w->Bool(x.violated);
  w->F64(x.violation_time);
  w->Str(x.violation_which);
  w->F64(x.violation_value);
  w->I64(x.violation_component);
  w->Str(x.violation_message);
  w->Str(x.violation_source);
  w->Bool(x.violation_measured);
  w->Bool(x.violation_singular);
  w->F64(x.max_e1_norm);
  w->F64(x.max_e2_norm);
  w->Str(x.filter);
  w->F64(x.intervention_cost);
  w->F64(x.peak_correction);
  w->F64s(x.onsets);
  w->F64s(x.releases);
  w->F64(x.active_time_fraction);
  w->F64(x.episode_return);
  w->I64(x.policy_steps);
  w->I64(x.steps);
  w->I64(x.derivative_evaluations);
  w->F64(x.wall_time_s);
  WriteLog(x.log, w);
}

DockingEpisodeResult ReadResult(ByteReader* r) {
  DockingEpisodeResult x;
  x.seed = r->U64();
  x.end_time = r->F64();
  x.violated = r->Bool();
  x.violation_time = r->F64();
  x.violation_which = r->Str();
  x.violation_value = r->F64();
  x.violation_component = static_cast<int>(r->I64());
  x.violation_message = r->Str();
  x.violation_source = r->Str();
  x.violation_measured = r->Bool();
  x.violation_singular = r->Bool();
  x.max_e1_norm = r->F64();
  x.max_e2_norm = r->F64();
  x.filter = r->Str();
  x.intervention_cost = r->F64();
  x.peak_correction = r->F64();
  x.onsets = r->F64s();
  x.releases = r->F64s();
  x.active_time_fraction = r->F64();
  x.episode_return = r->F64();
  x.policy_steps = static_cast<int>(r->I64());
  x.steps = static_cast<long>(r->I64());
  x.derivative_evaluations = static_cast<long>(r->I64());
  x.wall_time_s = r->F64();
  x.log = ReadLog(r);
  return x;
}

}  // namespace

std::string EncodeEpisodeResults(const std::vector<DockingEpisodeResult>& results) {
  ByteWriter w;
  w.U64(kTag);
  w.U64(results.size());
  for (const DockingEpisodeResult& r : results) WriteResult(r, &w);
  return w.Take();
}

std::vector<DockingEpisodeResult> DecodeEpisodeResults(std::string_view bytes) {
  ByteReader r(bytes, "DecodeEpisodeResults");
  if (bytes.size() < 8 || r.U64() != kTag) {
    throw std::invalid_argument("DecodeEpisodeResults: not episode results of this version (wrong tag)");
  }
  const std::uint64_t n = r.U64();
  if (n > bytes.size()) r.Fail("a count of " + std::to_string(n) + " results");
  std::vector<DockingEpisodeResult> results;
  results.reserve(n);
  for (std::uint64_t k = 0; k < n; ++k) results.push_back(ReadResult(&r));
  r.End();
  return results;
}

}  // namespace safedock
