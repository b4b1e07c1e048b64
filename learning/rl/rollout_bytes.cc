#include "safedock/learning/rl/rollout_bytes.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "safedock/common/byte_codec.h"

namespace safedock::rl {

namespace {

// Format tags with a version: bytes of another version are refused, not misread.
constexpr std::uint64_t kRolloutTag = 0x53445252000001ULL;   // "SDRR", version 1
constexpr std::uint64_t kRecordsTag = 0x53444552000001ULL;   // "SDER" (records), version 1
constexpr std::uint64_t kMaxCount = std::uint64_t{1} << 40;  // far above any real size

void WriteMatrix(const Eigen::MatrixXd& m, ByteWriter* w) {
  w->U64(static_cast<std::uint64_t>(m.rows()));
  w->U64(static_cast<std::uint64_t>(m.cols()));
  w->F64Array(m.data(), static_cast<std::size_t>(m.size()));
}

Eigen::MatrixXd ReadMatrix(ByteReader* r) {
  const std::size_t rows = r->Count(kMaxCount, "rows");
  const std::size_t cols = r->Count(kMaxCount, "columns");
  if (rows != 0 && cols > kMaxCount / rows) r->Fail("a matrix of " + std::to_string(rows) + " x " + std::to_string(cols));
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  r->F64Array(m.data(), rows * cols);
  return m;
}

void WriteVector(const Eigen::VectorXd& v, ByteWriter* w) {
  w->U64(static_cast<std::uint64_t>(v.size()));
  w->F64Array(v.data(), static_cast<std::size_t>(v.size()));
}

Eigen::VectorXd ReadVector(ByteReader* r) {
  const std::size_t n = r->Count(kMaxCount, "vector entries");
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  r->F64Array(v.data(), n);
  return v;
}

void WriteRecord(const EpisodeRecord& e, ByteWriter* w) {
  w->U64(e.seed);
  w->F64(e.episode_return);
  w->I64(e.length);
  w->Bool(e.terminated);
  w->U64(e.metrics.size());
  for (const auto& [name, value] : e.metrics) {
    w->Str(name);
    w->F64(value);
  }
  w->I64(e.environment);
  w->I64(e.end_step);
}

EpisodeRecord ReadRecord(ByteReader* r) {
  EpisodeRecord e;
  e.seed = r->U64();
  e.episode_return = r->F64();
  e.length = static_cast<int>(r->I64());
  e.terminated = r->Bool();
  const std::size_t metrics = r->Count(1 << 16, "metrics");
  for (std::size_t k = 0; k < metrics; ++k) {
    std::string name = r->Str();
    const double value = r->F64();
    e.metrics.emplace_back(std::move(name), value);
  }
  e.environment = static_cast<int>(r->I64());
  e.end_step = static_cast<int>(r->I64());
  return e;
}

void WriteRecords(const std::vector<EpisodeRecord>& records, ByteWriter* w) {
  w->U64(records.size());
  for (const EpisodeRecord& e : records) WriteRecord(e, w);
}

std::vector<EpisodeRecord> ReadRecords(ByteReader* r) {
  const std::size_t n = r->Count(kMaxCount, "episodes");
  std::vector<EpisodeRecord> records;
  for (std::size_t k = 0; k < n; ++k) records.push_back(ReadRecord(r));
  return records;
}

void CheckTag(ByteReader* r, std::uint64_t tag, const char* what) {
  if (r->U64() != tag) r->Fail(std::string("not ") + what + " of this version (wrong tag)");
}

}  // namespace

std::string EncodeRollout(const Rollout& rollout) {
  ByteWriter w;
  w.U64(kRolloutTag);
  const PpoBatch& b = rollout.batch;
  WriteMatrix(b.observations, &w);
  WriteMatrix(b.actions, &w);
  WriteVector(b.old_logp, &w);
  WriteMatrix(b.old_mean, &w);
  WriteMatrix(b.old_log_std, &w);
  WriteVector(b.advantages, &w);
  WriteVector(b.returns, &w);
  w.U64(rollout.transitions.size());
  for (const Transition& t : rollout.transitions) {
    w.F64(t.reward);
    w.F64(t.value);
    w.F64(t.next_value);
    w.Bool(t.terminated);
    w.Bool(t.truncated);
  }
  WriteMatrix(rollout.raw_observations, &w);
  WriteRecords(rollout.episodes, &w);
  return w.Take();
}

Rollout DecodeRollout(std::string_view bytes) {
  ByteReader r(bytes, "DecodeRollout");
  CheckTag(&r, kRolloutTag, "a rollout");
  Rollout rollout;
  PpoBatch& b = rollout.batch;
  b.observations = ReadMatrix(&r);
  b.actions = ReadMatrix(&r);
  b.old_logp = ReadVector(&r);
  b.old_mean = ReadMatrix(&r);
  b.old_log_std = ReadMatrix(&r);
  b.advantages = ReadVector(&r);
  b.returns = ReadVector(&r);
  const std::size_t n = r.Count(kMaxCount, "transitions");
  const auto cols = static_cast<std::size_t>(b.actions.cols());
  if (n != cols || static_cast<std::size_t>(b.observations.cols()) != cols ||
      static_cast<std::size_t>(b.old_logp.size()) != cols || static_cast<std::size_t>(b.old_mean.cols()) != cols ||
      static_cast<std::size_t>(b.old_log_std.cols()) != cols) {
    r.Fail("inconsistent sample counts");
  }
  rollout.transitions.resize(n);
  for (Transition& t : rollout.transitions) {
    t.reward = r.F64();
    t.value = r.F64();
    t.next_value = r.F64();
    t.terminated = r.Bool();
    t.truncated = r.Bool();
  }
  rollout.raw_observations = ReadMatrix(&r);
  rollout.episodes = ReadRecords(&r);
  r.End();
  return rollout;
}

std::string EncodeEpisodeRecords(const std::vector<EpisodeRecord>& records) {
  ByteWriter w;
  w.U64(kRecordsTag);
  WriteRecords(records, &w);
  return w.Take();
}

std::vector<EpisodeRecord> DecodeEpisodeRecords(std::string_view bytes) {
  ByteReader r(bytes, "DecodeEpisodeRecords");
  CheckTag(&r, kRecordsTag, "episode records");
  std::vector<EpisodeRecord> records = ReadRecords(&r);
  r.End();
  return records;
}

void MergeRollouts(const std::vector<Rollout>& parts, Rollout* merged) {
  if (parts.empty()) throw std::invalid_argument("MergeRollouts: no parts");
  Eigen::Index n = 0;
  const Eigen::Index d_obs = parts.front().batch.observations.rows();
  const Eigen::Index d_act = parts.front().batch.actions.rows();
  for (const Rollout& p : parts) {
    if (p.batch.observations.rows() != d_obs || p.batch.actions.rows() != d_act) {
      throw std::invalid_argument("MergeRollouts: the parts' observation or action sizes differ");
    }
    n += p.size();
  }
  PpoBatch& b = merged->batch;
  b.observations.resize(d_obs, n);
  b.actions.resize(d_act, n);
  b.old_logp.resize(n);
  b.old_mean.resize(d_act, n);
  b.old_log_std.resize(d_act, n);
  b.advantages.resize(n);
  b.returns.resize(n);
  merged->raw_observations.resize(d_obs, n);
  merged->transitions.clear();
  merged->episodes.clear();
  Eigen::Index at = 0;
  for (const Rollout& p : parts) {
    const Eigen::Index m = p.size();
    b.observations.middleCols(at, m) = p.batch.observations;
    b.actions.middleCols(at, m) = p.batch.actions;
    b.old_logp.segment(at, m) = p.batch.old_logp;
    b.old_mean.middleCols(at, m) = p.batch.old_mean;
    b.old_log_std.middleCols(at, m) = p.batch.old_log_std;
    b.advantages.segment(at, m) = p.batch.advantages;
    b.returns.segment(at, m) = p.batch.returns;
    merged->raw_observations.middleCols(at, m) = p.raw_observations;
    merged->transitions.insert(merged->transitions.end(), p.transitions.begin(), p.transitions.end());
    merged->episodes.insert(merged->episodes.end(), p.episodes.begin(), p.episodes.end());
    at += m;
  }
  std::stable_sort(merged->episodes.begin(), merged->episodes.end(), [](const EpisodeRecord& a, const EpisodeRecord& c) {
    return a.end_step != c.end_step ? a.end_step < c.end_step : a.environment < c.environment;
  });
}

}  // namespace safedock::rl
