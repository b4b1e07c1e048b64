#include "safedock/systems/primitives/sampled_gaussian_noise.h"

#include <cmath>
#include <stdexcept>

#include "safedock/common/format.h"

namespace safedock {

namespace {

// A uniform double in [0, 1) from the top 53 bits of one draw.
double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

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
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  for (Eigen::Index i = 0; i < w.size(); i += 2) {
    // Box-Muller: two independent standard normals from two uniforms, u1 in (0, 1].
    const double radius = std::sqrt(-2.0 * std::log(1.0 - Uniform(rng)));
    const double angle = kTwoPi * Uniform(rng);
    w[i] = sigma_[i] * radius * std::cos(angle);
    if (i + 1 < w.size()) w[i + 1] = sigma_[i + 1] * radius * std::sin(angle);
  }
}

}  // namespace safedock
