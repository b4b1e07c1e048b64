#include "safedock/systems/control/sampled_policy.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace safedock {

namespace {

std::shared_ptr<const Policy> NotNull(std::shared_ptr<const Policy> policy) {
  if (!policy) throw std::invalid_argument("SampledPolicy: the policy is null");
  return policy;
}

}  // namespace

SampledPolicy::SampledPolicy(std::shared_ptr<const Policy> policy, double period, const Eigen::VectorXd& lower,
                             const Eigen::VectorXd& upper, std::uint64_t seed, double offset, std::string name)
    : LeafSystem(std::move(name)),
      policy_(NotNull(std::move(policy))),
      period_(period),
      offset_(offset),
      lower_(lower),
      upper_(upper),
      seed_(seed) {
  const int n = policy_->action_size();
  if (lower_.size() != n || upper_.size() != n) {
    throw std::invalid_argument("SampledPolicy '" + get_name() + "': the bounds have sizes " +
                                std::to_string(lower_.size()) + " and " + std::to_string(upper_.size()) +
                                ", the policy's action size is " + std::to_string(n));
  }
  for (int i = 0; i < n; ++i) {
    if (!(lower_[i] <= upper_[i])) {
      std::ostringstream msg;
      msg << "SampledPolicy '" << get_name() << "': need lower[i] <= upper[i]; at i = " << i << " lower = " << lower_[i]
          << ", upper = " << upper_[i];
      throw std::invalid_argument(msg.str());
    }
  }
  observation_ = &DeclareVectorInputPort("observation", policy_->observation_size());
  DeclareDiscreteState(n);
  rng_ = DeclareAbstractState(std::mt19937_64(seed));
  observation_copy_ = DeclareScratch(Eigen::VectorXd(Eigen::VectorXd::Zero(policy_->observation_size())));
  DeclarePeriodicUnrestrictedUpdateEvent(period, offset, [this](Context* c) { Sample(c); });
  DeclareVectorOutputPort(
      "action", n, [](const Context& c, Eigen::Ref<Eigen::VectorXd> a) { a = c.get_discrete_state_vector(); },
      OutputDependencies::None());
}

std::pair<Eigen::VectorXd, Eigen::VectorXd> SampledPolicy::SeedActionBounds() {
  Eigen::VectorXd upper(9);
  upper << 0.75, 0.75, 0.75, 0.75, 0.75, 0.75, 0.15, 0.15, 0.15;
  return {-upper, upper};
}

void SampledPolicy::SetSeed(Context* context, std::uint64_t seed) const {
  ValidateContext(*context);
  context->get_mutable_abstract_state<std::mt19937_64>(rng_).seed(seed);
}

const std::mt19937_64& SampledPolicy::get_generator(const Context& context) const {
  ValidateContext(context);
  return context.get_abstract_state<std::mt19937_64>(rng_);
}

void SampledPolicy::Sample(Context* c) const {
  Eigen::VectorXd& observation = c->get_scratch<Eigen::VectorXd>(observation_copy_);
  observation = observation_->Eval(*c);  // same size: no allocation
  std::mt19937_64& rng = c->get_mutable_abstract_state<std::mt19937_64>(rng_);
  VectorView action = c->get_mutable_discrete_state_vector();
  policy_->Act(observation, rng, action);
  for (Eigen::Index i = 0; i < action.size(); ++i) {
    if (std::isnan(action[i])) {
      std::ostringstream msg;
      msg << "sampled policy '" << GetSystemPathname() << "': the policy's action element " << i
          << " is NaN at t = " << c->get_time();
      throw std::runtime_error(msg.str());
    }
    action[i] = std::min(std::max(action[i], lower_[i]), upper_[i]);
  }
}

}  // namespace safedock
