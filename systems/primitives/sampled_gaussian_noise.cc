#include "safedock/systems/primitives/sampled_gaussian_noise.h"

#include <cmath>
#include <stdexcept>

#include "safedock/common/format.h"
#include "safedock/common/random_numbers.h"

namespace safedock {

SampledGaussianNoise::SampledGaussianNoise(const Eigen::VectorXd& sigma, double period, std::uint64_t seed,
                                           std::string name)
    : LeafSystem(std::move(name)), sigma_(sigma), period_(period) {
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    if (!(std::isfinite(sigma[i]) && sigma[i] >= 0.0)) {
      throw std::invalid_argument("SampledGaussianNoise '" + get_name() + "': sigma[" + std::to_string(i) +
                                  "] = " + FormatDouble(sigma[i]) + ", expected a finite number >= 0");
    }
  }
  if (!(std::isfinite(period) && period > 0.0)) {
    throw std::invalid_argument("SampledGaussianNoise '" + get_name() + "': period = " + FormatDouble(period) +
                                " s, expected 0 < period < inf");
  }
  const int n = static_cast<int>(sigma.size());
  const InputPort& u = DeclareVectorInputPort("u", n);
  DeclareDiscreteState(n);
  rng_ = DeclareAbstractState(std::mt19937_64(seed));
  DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, [this](Context* c) { Draw(c); });
  DeclareVectorOutputPort(
      "y", n, [&u](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { y = u.Eval(c) + c.get_discrete_state_vector(); },
      OutputDependencies::AllInputs());
}

void SampledGaussianNoise::SetSeed(Context* context, std::uint64_t seed) const {
  ValidateContext(*context);
  context->get_mutable_abstract_state<std::mt19937_64>(rng_).seed(seed);
}

void SampledGaussianNoise::Draw(Context* c) const {
  std::mt19937_64& rng = c->get_mutable_abstract_state<std::mt19937_64>(rng_);
  VectorView w = c->get_mutable_discrete_state_vector();
  for (Eigen::Index i = 0; i < w.size(); i += 2) {
    const auto [z0, z1] = StandardNormalPair(rng);
    w[i] = sigma_[i] * z0;
    if (i + 1 < w.size()) w[i + 1] = sigma_[i + 1] * z1;
  }
}

}  // namespace safedock
