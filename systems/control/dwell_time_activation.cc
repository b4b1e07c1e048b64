#include "safedock/systems/control/dwell_time_activation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace safedock {

double DwellTimeActivation::Interventions::ActiveTime(double t) const {
  double total = 0.0;
  for (size_t i = 0; i < onsets.size(); ++i) {
    const double end = i < releases.size() ? releases[i] : t;
    total += std::max(0.0, std::min(end, t) - onsets[i]);
  }
  return total;
}

DwellTimeActivation::History::History(int cap)
    : capacity(cap), t(cap), m(cap), q_t(cap), q_m(cap) {}

void DwellTimeActivation::History::Clear() {
  head = count = q_head = q_count = 0;
  started = false;
  active_at_start = false;
}

void DwellTimeActivation::History::Record(double time_now, double value, double dwell_time) {
  if (count > 0) {
    const double last = this->time(count - 1);
    if (time_now < last) Clear();           // time went back: a new run in this context
    else if (time_now == last) return;      // the same instant again (an event)
  }
  // Raw samples.
  if (count == capacity) {
    head = (head + 1) % capacity;
    --count;
  }
  t[(head + count) % capacity] = time_now;
  m[(head + count) % capacity] = value;
  ++count;
  // Keep exactly one sample at or before the earliest window start still needed.
  const double window_start = time_now - dwell_time;
  while (count >= 2 && this->time(1) <= window_start) {
    head = (head + 1) % capacity;
    --count;
  }
  // Monotone queue: drop dominated candidates at the back, expired ones at the front.
  while (q_count > 0 && q_m[(q_head + q_count - 1) % capacity] <= value) --q_count;
  if (q_count == capacity) {
    q_head = (q_head + 1) % capacity;
    --q_count;
  }
  q_t[(q_head + q_count) % capacity] = time_now;
  q_m[(q_head + q_count) % capacity] = value;
  ++q_count;
  while (q_count > 0 && q_t[q_head] < window_start) {
    q_head = (q_head + 1) % capacity;
    --q_count;
  }
}

DwellTimeActivation::DwellTimeActivation(double lambda, double dwell_time, int history_capacity, std::string name)
    : LeafSystem(std::move(name)), lambda_(lambda), dwell_time_(dwell_time) {
  if (!(lambda > 0.0 && lambda < 1.0)) {
    throw std::invalid_argument("DwellTimeActivation: lambda = " + std::to_string(lambda) + ", expected 0 < lambda < 1");
  }
  if (!(dwell_time > 0.0) || !std::isfinite(dwell_time)) {
    throw std::invalid_argument("DwellTimeActivation: dwell_time = " + std::to_string(dwell_time) + ", expected > 0");
  }
  if (history_capacity < 2) throw std::invalid_argument("DwellTimeActivation: history_capacity must be >= 2");
  const InputPort& e2 = DeclareVectorInputPort("e2_norm", 1);
  history_ = DeclareScratch(History(history_capacity));
  Interventions empty;
  empty.onsets.reserve(64);
  empty.releases.reserve(64);
  interventions_ = DeclareAbstractState(empty);
  // M at the context's state, shared by alpha and both witnesses. Recording the
  // sample at t (the per-step publish) leaves M(t) as it was, so the cached value
  // stays right although the history is scratch, not state.
  window_maximum_ = DeclareCacheEntry("window_maximum", 1, [this](const Context& c, Eigen::Ref<Eigen::VectorXd> m) {
    m[0] = WindowMaximum(c);
  });
  DeclareVectorOutputPort(
      "alpha", 1,
      [this](const Context& c, Eigen::Ref<Eigen::VectorXd> alpha) {
        alpha[0] = std::max(0.0, EvalCacheEntry(c, window_maximum_)[0] - lambda_);
      },
      OutputDependencies::AllInputs());
  // Record the past after every accepted step (and at initialisation).
  DeclarePerStepPublishEvent([this, &e2](const Context& c) {
    History& h = c.get_scratch<History>(history_);
    const double value = e2.Eval(c)[0];
    if (!h.started || (h.count > 0 && c.get_time() < h.time(h.count - 1))) {
      h.Clear();
      h.started = true;
      h.start_time = c.get_time();
      h.active_at_start = value > lambda_;
    }
    h.Record(c.get_time(), value, dwell_time_);
  });
  auto guard = [this](const Context& c) { return EvalCacheEntry(c, window_maximum_)[0] - lambda_; };
  DeclareWitnessFunction("activation_onset", WitnessDirection::kNegativeToPositive, guard, [this](Context* c) {
    c->get_mutable_abstract_state<Interventions>(interventions_).onsets.push_back(c->get_time());
  });
  DeclareWitnessFunction("activation_release", WitnessDirection::kPositiveToNegative, guard, [this](Context* c) {
    c->get_mutable_abstract_state<Interventions>(interventions_).releases.push_back(c->get_time());
  });
}

double DwellTimeActivation::Maximum(const History& h, double t, double now_value) const {
  double best = now_value;
  if (h.count == 0) return best;
  const double window_start = t - dwell_time_;
  const double last = h.time(h.count - 1);
  if (t >= last) {
    // Candidates in [window_start, last]: the first queued one at or after the start.
    for (int i = 0; i < h.q_count; ++i) {
      const int k = (h.q_head + i) % h.capacity;
      if (h.q_t[k] >= window_start) {
        best = std::max(best, h.q_m[k]);
        break;
      }
    }
  } else {
    // Asked about an earlier time than recorded (not during a simulation): scan.
    for (int i = 0; i < h.count; ++i) {
      if (h.time(i) >= window_start && h.time(i) <= t) best = std::max(best, h.value(i));
    }
  }
  // The window's left end, interpolated between the steps around it.
  if (h.time(0) <= window_start) {
    int lo = 0, hi = h.count - 1;
    if (h.time(hi) <= window_start) {
      best = std::max(best, h.value(hi));
    } else {
      while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        (h.time(mid) <= window_start ? lo : hi) = mid;
      }
      const double w = (window_start - h.time(lo)) / (h.time(hi) - h.time(lo));
      best = std::max(best, (1.0 - w) * h.value(lo) + w * h.value(hi));
    }
  }
  return best;
}

double DwellTimeActivation::WindowMaximum(const Context& context) const {
  ValidateContext(context);
  const History& h = context.get_scratch<History>(history_);
  return Maximum(h, context.get_time(), get_input_port(0).Eval(context)[0]);
}

DwellTimeActivation::Interventions DwellTimeActivation::GetInterventions(const Context& context) const {
  ValidateContext(context);
  Interventions result = context.get_abstract_state<Interventions>(interventions_);
  const History& h = context.get_scratch<History>(history_);
  if (h.started && h.active_at_start) result.onsets.insert(result.onsets.begin(), h.start_time);
  return result;
}

}  // namespace safedock
