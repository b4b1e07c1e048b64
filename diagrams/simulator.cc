#include "safedock/diagrams/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "safedock/diagrams/integrators/ode_solver.h"
#include "safedock/systems/framework/leaf_system.h"
#include "safedock/systems/framework/recoverable_evaluation_error.h"

namespace safedock {

std::string to_string(IntegratorScheme scheme) {
  switch (scheme) {
    case IntegratorScheme::kCvodeBdf: return "cvode-bdf";
    case IntegratorScheme::kCvodeAdams: return "cvode-adams";
    case IntegratorScheme::kArkodeErk: return "arkode-erk";
    case IntegratorScheme::kRk4: return "rk4";
    case IntegratorScheme::kDopri5: return "dopri5";
  }
  return "unknown";
}

IntegratorScheme ParseIntegratorScheme(std::string_view name) {
  for (auto s : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kCvodeAdams, IntegratorScheme::kArkodeErk,
                 IntegratorScheme::kRk4, IntegratorScheme::kDopri5}) {
    if (name == to_string(s)) return s;
  }
  throw std::invalid_argument("unknown integrator '" + std::string(name) +
                              "'; expected one of cvode-bdf, cvode-adams, arkode-erk, rk4, dopri5");
}

namespace {

// A periodic event of some leaf, with the index of its next firing.
struct TimedEvent {
  enum Kind { kUnrestricted, kDiscrete, kPublish } kind;
  int leaf;
  int index;
  PeriodicTiming timing;
  long k = 0;
  double next_time = 0.0;
  void Advance() { next_time = timing.offset + static_cast<double>(++k) * timing.period; }
};

struct EventRef {
  int leaf;
  int index;
};

std::string Describe(const LeafSystem& leaf) { return "system '" + leaf.GetSystemPathname() + "'"; }

}  // namespace

class Simulator::Impl final : public internal::OdeProblem {
 public:
  Impl(const System& system, std::unique_ptr<Context> context, SimulatorConfig config)
      : system_(system), context_(context ? std::move(context) : system.CreateDefaultContext()), config_(config) {
    system_.ValidateContext(*context_);
    if (context_->get_parent() != nullptr) throw std::invalid_argument("Simulator needs a root context");
    ValidateConfig();
    system_.AppendLeafSystems(&leaves_);
    System::AppendLeafContexts(context_.get(), &leaf_contexts_);
    for (int l = 0; l < static_cast<int>(leaves_.size()); ++l) {
      const LeafSystem& leaf = *leaves_[l];
      for (int i = 0; i < static_cast<int>(leaf.periodic_unrestricted_updates().size()); ++i) {
        timed_.push_back({TimedEvent::kUnrestricted, l, i, leaf.periodic_unrestricted_updates()[i].timing});
      }
      for (int i = 0; i < static_cast<int>(leaf.periodic_discrete_updates().size()); ++i) {
        timed_.push_back({TimedEvent::kDiscrete, l, i, leaf.periodic_discrete_updates()[i].timing});
      }
      for (int i = 0; i < static_cast<int>(leaf.publish_events().size()); ++i) {
        const PublishEvent& e = leaf.publish_events()[i];
        if (e.per_step) {
          per_step_.push_back({l, i});
        } else {
          timed_.push_back({TimedEvent::kPublish, l, i, e.timing});
        }
      }
      for (int i = 0; i < static_cast<int>(leaf.witness_functions().size()); ++i) {
        witnesses_.push_back({l, i});
        const WitnessDirection d = leaf.witness_functions()[i].direction;
        directions_.push_back(d == WitnessDirection::kPositiveToNegative   ? -1
                              : d == WitnessDirection::kNegativeToPositive ? 1
                                                                           : 0);
      }
    }
    // Order at one instant: unrestricted, then discrete, then publish (stable otherwise).
    std::stable_sort(timed_.begin(), timed_.end(),
                     [](const TimedEvent& a, const TimedEvent& b) { return a.kind < b.kind; });
    discrete_next_ = Eigen::VectorXd::Zero(system_.num_discrete_states());
  }

  // OdeProblem.
  int size() const override { return system_.num_continuous_states(); }
  int num_guards() const override { return static_cast<int>(witnesses_.size()); }
  const std::vector<int>& guard_directions() const override { return directions_; }

  void Derivatives(double t, const double* x, double* xdot) override {
    ++derivative_evaluations_;
    SetTimeAndState(t, x);
    system_.CalcTimeDerivatives(*context_, Eigen::Map<Eigen::VectorXd>(xdot, size()));
  }

  void Guards(double t, const double* x, double* g) override {
    SetTimeAndState(t, x);
    for (size_t j = 0; j < witnesses_.size(); ++j) {
      const auto& [l, i] = witnesses_[j];
      const WitnessFunction& w = leaves_[l]->witness_functions()[i];
      g[j] = w.guard(*leaf_contexts_[l]);
      if (!std::isfinite(g[j])) {
        std::ostringstream msg;
        msg << Describe(*leaves_[l]) << ": witness '" << w.name << "' is not finite (" << g[j] << ") at t = " << t;
        throw std::runtime_error(msg.str());
      }
    }
  }

  void Initialize() {
    const double t0 = context_->get_time();
    if (!std::isfinite(t0)) throw std::invalid_argument("Simulator: the context's time is not finite");
    CheckStateFinite("the initial state");
    for (TimedEvent& e : timed_) {
      // The first firing at or after t0: k = ceil((t0 - offset) / period), k >= 0.
      long k = 0;
      if (t0 > e.timing.offset) k = static_cast<long>(std::ceil((t0 - e.timing.offset) / e.timing.period));
      while (k > 0 && e.timing.offset + static_cast<double>(k - 1) * e.timing.period >= t0) --k;
      while (e.timing.offset + static_cast<double>(k) * e.timing.period < t0) ++k;
      e.k = k;
      e.next_time = e.timing.offset + static_cast<double>(k) * e.timing.period;
    }
    internal::OdeSolverSettings s;
    s.rtol = config_.rtol;
    s.atol = config_.atol;
    s.max_step = config_.max_step;
    s.min_step = config_.min_step;
    s.fixed_step = config_.fixed_step;
    s.witness_tolerance = config_.witness_tolerance;
    if (size() == 0) {
      solver_ = internal::MakeRk4Solver(this, s);  // no state: steps straight to the next stop
    } else {
      switch (config_.integrator) {
        case IntegratorScheme::kCvodeBdf: solver_ = internal::MakeCvodeSolver(this, s, true); break;
        case IntegratorScheme::kCvodeAdams: solver_ = internal::MakeCvodeSolver(this, s, false); break;
        case IntegratorScheme::kArkodeErk: solver_ = internal::MakeArkodeErkSolver(this, s); break;
        case IntegratorScheme::kRk4: solver_ = internal::MakeRk4Solver(this, s); break;
        case IntegratorScheme::kDopri5: solver_ = internal::MakeDopri5Solver(this, s); break;
      }
    }
    derivative_evaluations_ = 0;
    stats_ = SimulatorStatistics{};
    last_witness_ = -1;
    terminating_ = -1;
    restart_pending_ = false;
    Wrap([&] {
      RestartSolver();
      PublishPerStep();
    });
    restarts_at_init_ = solver_->counters().restarts;
    initialized_ = true;
    epoch_seen_ = storage().epoch;
  }

  SimulatorStatus AdvanceTo(double t_final) {
    if (!initialized_) Initialize();
    if (!(t_final >= context_->get_time())) {
      std::ostringstream msg;
      msg << "Simulator: AdvanceTo(" << t_final << ") is before the current time " << context_->get_time();
      throw std::invalid_argument(msg.str());
    }
    terminating_ = -1;
    Wrap([&] {
      // The user changed the context, or the last call ended at a termination.
      if (storage().epoch != epoch_seen_ || restart_pending_) RestartSolver();
      restart_pending_ = false;
      int witness_streak = 0;
      while (true) {
        const double t = context_->get_time();
        if (HandleTimedEvents(t)) RestartSolver();
        if (t >= t_final) break;
        if (StepToward(t, t_final, &witness_streak)) break;
      }
    });
    epoch_seen_ = storage().epoch;
    if (terminating_ >= 0) return TakeTermination();
    SimulatorStatus status;
    status.time = context_->get_time();
    return status;
  }

  SimulatorStatistics statistics() const {
    SimulatorStatistics s = stats_;
    if (solver_) {
      const internal::OdeSolverCounters c = solver_->counters();
      s.steps = c.steps;
      s.rejected_steps = c.rejected_steps;
      s.jacobian_evaluations = c.jacobian_evaluations;
      s.integrator_restarts = c.restarts - restarts_at_init_;
    }
    s.derivative_evaluations = derivative_evaluations_;
    return s;
  }

  const System& system_;
  std::unique_ptr<Context> context_;
  SimulatorConfig config_;
  std::function<void(const Context&)> monitor_;
  std::unique_ptr<internal::OdeSolver> solver_;

 private:
  internal::ContextStorage& storage() { return *context_->storage_; }

  void ValidateConfig() const {
    auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
    if (!positive(config_.rtol) || !positive(config_.atol)) {
      throw std::invalid_argument("SimulatorConfig: rtol and atol must be positive and finite");
    }
    if (!positive(config_.fixed_step) || !positive(config_.witness_tolerance)) {
      throw std::invalid_argument("SimulatorConfig: fixed_step and witness_tolerance must be positive and finite");
    }
    if (!(config_.max_step >= 0.0)) throw std::invalid_argument("SimulatorConfig: max_step must be >= 0");
    if (!(config_.min_step >= 0.0)) throw std::invalid_argument("SimulatorConfig: min_step must be >= 0");
  }

  // Runs `f`, adding the simulated system's name to failures of the method itself.
  // Errors thrown by blocks already name their block and pass unchanged (keeping
  // their type, e.g. a funnel violation).
  template <class F>
  void Wrap(F&& f) {
    try {
      f();
    } catch (const internal::OdeSolverError& e) {
      throw IntegrationFailure("simulating '" + system_.GetSystemPathname() + "' with " + solver_->name() + ": " +
                               e.what());
    }
  }

  double* ScratchState() {
    if (scratch_state_.size() != size()) scratch_state_.resize(size());
    return scratch_state_.data();
  }

  // Moves the context to (t, x). When it is there already (SUNDIALS evaluates the
  // guards at the step's end point, where the step's result then lands too), the
  // cache stays valid and nothing is computed twice.
  void SetTimeAndState(double t, const double* x) {
    internal::ContextStorage& st = storage();
    const Eigen::Map<const Eigen::VectorXd> state(x, size());
    if (st.time == t && st.continuous_state == state) return;
    st.time = t;
    st.continuous_state = state;
    ++st.epoch;
  }

  void RestartSolver() {
    CheckStateFinite("the state after an event");
    solver_->Reset(context_->get_time(), storage().continuous_state.data());
  }

  void CheckStateFinite(const char* what) const {
    for (size_t l = 0; l < leaves_.size(); ++l) {
      const Context& c = *leaf_contexts_[l];
      if (!c.get_continuous_state_vector().allFinite() || !c.get_discrete_state_vector().allFinite()) {
        std::ostringstream msg;
        msg << Describe(*leaves_[l]) << ": " << what << " is not finite at t = " << c.get_time();
        throw std::runtime_error(msg.str());
      }
    }
  }

  // One integrator step from t toward t_final, stopping at the next update time and
  // at witness crossings; returns whether a witness handler requested termination
  // (the context is then at the crossing, the solver not yet restarted).
  bool StepToward(double t, double t_final, int* witness_streak) {
    // Updates stop the integrator; publishes do not (they are sampled from the
    // method's dense output after the step).
    double t_stop = t_final;
    for (const TimedEvent& e : timed_) {
      if (e.kind != TimedEvent::kPublish) t_stop = std::min(t_stop, e.next_time);
    }
    if (t_stop - t <= std::max(config_.min_step, 4.0 * std::numeric_limits<double>::epsilon() * std::abs(t))) {
      // A sliver too short for any method (e.g. a witness just before an event):
      // step over it with the state held; the error is below |xdot| * min_step.
      storage().time = t_stop;
      context_->Invalidate();
      RestartSolver();
      return false;
    }
    const internal::OdeStepResult r = solver_->Step(t_stop, ScratchState());
    PublishInsideStep(r.t);
    SetTimeAndState(r.t, scratch_state_.data());
    if (r.root_found && HandleWitnesses(r)) {
      if (terminating_ >= 0) {
        // Restarting now would evaluate the system at the crossing, where a block
        // may be undefined (a funnel's boundary); the next AdvanceTo() restarts.
        restart_pending_ = true;
        return true;
      }
      if (++*witness_streak > 1000) {
        std::ostringstream msg;
        msg << "more than 1000 witness triggers in a row at t = " << r.t << " (a Zeno condition?)";
        throw std::runtime_error(msg.str());
      }
      RestartSolver();
    } else {
      *witness_streak = 0;
    }
    PublishPerStep();
    return false;
  }

  // The status of the termination that HandleWitnesses() recorded; forgets it.
  SimulatorStatus TakeTermination() {
    SimulatorStatus s;
    s.reason = SimulatorStatus::Reason::kTerminated;
    s.time = context_->get_time();
    const auto& [l, i] = witnesses_[terminating_];
    const System& requester = termination_.system() != nullptr ? *termination_.system() : *leaves_[l];
    s.system_path = requester.GetSystemPathname();
    s.event_name = leaves_[l]->witness_functions()[i].name;
    s.message = termination_.message();
    s.payload = termination_.payload();
    terminating_ = -1;
    termination_ = EventStatus::DidNothing();
    return s;
  }

  // Fires every timed event due at t; returns whether any state may have changed.
  bool HandleTimedEvents(double t) {
    bool any_due = false;
    for (const TimedEvent& e : timed_) any_due = any_due || e.next_time <= t;
    if (!any_due) return false;
    bool changed = false;
    // Unrestricted updates, in order.
    for (TimedEvent& e : timed_) {
      if (e.kind != TimedEvent::kUnrestricted || e.next_time > t) continue;
      leaves_[e.leaf]->periodic_unrestricted_updates()[e.index].handler(leaf_contexts_[e.leaf]);
      context_->Invalidate();
      ++stats_.unrestricted_updates;
      changed = true;
    }
    // Discrete updates: all computed from the same context, then applied together.
    bool any_discrete = false;
    for (TimedEvent& e : timed_) {
      if (e.kind != TimedEvent::kDiscrete || e.next_time > t) continue;
      if (!any_discrete) discrete_next_ = storage().discrete_state;
      any_discrete = true;
      Context& c = *leaf_contexts_[e.leaf];
      leaves_[e.leaf]->periodic_discrete_updates()[e.index].handler(c, discrete_next_.segment(c.xd_start_, c.xd_size_));
      if (!discrete_next_.segment(c.xd_start_, c.xd_size_).allFinite()) {
        std::ostringstream msg;
        msg << Describe(*leaves_[e.leaf]) << ": a discrete update produced a non-finite state at t = " << t;
        throw std::runtime_error(msg.str());
      }
      ++stats_.discrete_updates;
    }
    if (any_discrete) {
      storage().discrete_state = discrete_next_;
      context_->Invalidate();
      changed = true;
    }
    for (TimedEvent& e : timed_) {
      if (e.kind != TimedEvent::kPublish || e.next_time > t) continue;
      leaves_[e.leaf]->publish_events()[e.index].handler(*leaf_contexts_[e.leaf]);
      ++stats_.publishes;
    }
    for (TimedEvent& e : timed_) {
      while (e.next_time <= t) e.Advance();
    }
    return changed;
  }

  // Runs the handlers of the witnesses that crossed; returns whether any ran. A
  // crossing of the witness just handled, reported again right after the restart
  // (SUNDIALS 6.4 can do so), is ignored. The first handler that requests
  // termination is recorded in terminating_ and termination_ and ends the handling:
  // later witnesses crossing at the same time do not run.
  bool HandleWitnesses(const internal::OdeStepResult& r) {
    const double window = std::max(2.0 * config_.witness_tolerance,
                                   1e3 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(r.t)));
    bool any = false;
    for (size_t j = 0; j < witnesses_.size(); ++j) {
      if ((*r.crossings)[j] == 0) continue;
      if (static_cast<int>(j) == last_witness_ && r.t - last_witness_time_ <= window) continue;
      const auto& [l, i] = witnesses_[j];
      const WitnessFunction& w = leaves_[l]->witness_functions()[i];
      if (w.handler) {
        EventStatus status = w.handler(leaf_contexts_[l]);
        context_->Invalidate();
        if (status.reached_termination()) {
          terminating_ = static_cast<int>(j);
          termination_ = std::move(status);
        }
      }
      ++stats_.witness_triggers;
      last_witness_ = static_cast<int>(j);
      last_witness_time_ = r.t;
      any = true;
      if (terminating_ >= 0) break;
    }
    return any;
  }

  // Fires the periodic publishes due strictly before t_step, the time the last step
  // reached, in time order, each on the context moved to its time and the method's
  // dense-output state there (the discrete state does not change inside a step).
  // Those due at t_step itself fire with the timed events there, after the updates.
  void PublishInsideStep(double t_step) {
    while (true) {
      double t = t_step;
      for (const TimedEvent& e : timed_) {
        if (e.kind == TimedEvent::kPublish) t = std::min(t, e.next_time);
      }
      if (!(t < t_step)) return;
      if (dense_state_.size() != size()) dense_state_.resize(size());
      solver_->Interpolate(t, dense_state_.data());
      SetTimeAndState(t, dense_state_.data());
      for (TimedEvent& e : timed_) {
        if (e.kind != TimedEvent::kPublish || e.next_time != t) continue;
        leaves_[e.leaf]->publish_events()[e.index].handler(*leaf_contexts_[e.leaf]);
        ++stats_.publishes;
        e.Advance();
      }
    }
  }

  void PublishPerStep() {
    for (const auto& [l, i] : per_step_) {
      leaves_[l]->publish_events()[i].handler(*leaf_contexts_[l]);
      ++stats_.publishes;
    }
    if (monitor_) monitor_(*context_);
  }

  std::vector<const LeafSystem*> leaves_;
  std::vector<Context*> leaf_contexts_;
  std::vector<TimedEvent> timed_;
  std::vector<EventRef> per_step_;
  std::vector<EventRef> witnesses_;
  std::vector<int> directions_;
  Eigen::VectorXd discrete_next_;
  Eigen::VectorXd scratch_state_;
  Eigen::VectorXd dense_state_;  // the dense output at a publish time inside a step
  SimulatorStatistics stats_;
  long derivative_evaluations_ = 0;
  long restarts_at_init_ = 0;
  int last_witness_ = -1;
  double last_witness_time_ = 0.0;
  int terminating_ = -1;  // the witness (index in witnesses_) whose handler requested termination
  EventStatus termination_ = EventStatus::DidNothing();  // its status
  bool restart_pending_ = false;  // the last AdvanceTo() ended at a termination
  bool initialized_ = false;
  std::uint64_t epoch_seen_ = 0;
};

Simulator::Simulator(const System& system, std::unique_ptr<Context> context, SimulatorConfig config)
    : impl_(std::make_unique<Impl>(system, std::move(context), config)) {}

Simulator::~Simulator() = default;

void Simulator::Initialize() { impl_->Initialize(); }
SimulatorStatus Simulator::AdvanceTo(double t_final) { return impl_->AdvanceTo(t_final); }

namespace {

SimulatorStatus Failed(const Context& context, std::string system_path, const std::exception& error,
                       std::shared_ptr<const AbstractValue> payload, bool method_failed) {
  SimulatorStatus status;
  status.reason = SimulatorStatus::Reason::kFailed;
  status.time = context.get_time();
  status.system_path = std::move(system_path);
  status.message = error.what();
  status.payload = std::move(payload);
  status.error = std::current_exception();
  status.method_failed = method_failed;
  return status;
}

}  // namespace

SimulatorStatus Simulator::TryAdvanceTo(double t_final) {
  try {
    return impl_->AdvanceTo(t_final);
  } catch (const IntegrationFailure& failure) {
    return Failed(get_context(), impl_->system_.GetSystemPathname(), failure, nullptr, true);
  } catch (const RecoverableEvaluationError& error) {
    return Failed(get_context(), impl_->system_.GetSystemPathname(), error, error.payload(), false);
  }
}
const Context& Simulator::get_context() const { return *impl_->context_; }
Context& Simulator::get_mutable_context() { return *impl_->context_; }
void Simulator::set_monitor(std::function<void(const Context&)> monitor) { impl_->monitor_ = std::move(monitor); }
SimulatorStatistics Simulator::get_statistics() const { return impl_->statistics(); }
const SimulatorConfig& Simulator::get_config() const { return impl_->config_; }
std::string Simulator::get_integrator_name() const {
  return impl_->solver_ ? impl_->solver_->name() : to_string(impl_->config_.integrator);
}

}  // namespace safedock
