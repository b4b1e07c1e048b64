#include "safedock/systems/control/funnel_function.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace safedock {

namespace {

[[noreturn]] void Reject(const char* factory, const char* parameter, double value, const char* requirement) {
  std::ostringstream msg;
  msg << "FunnelFunction::" << factory << ": parameter " << parameter << " = " << value << " is invalid; need "
      << requirement;
  throw std::invalid_argument(msg.str());
}

}  // namespace

FunnelFunction FunnelFunction::Constant(double phi) {
  if (!(phi > 0.0) || !std::isfinite(phi)) Reject("Constant", "phi", phi, "0 < phi < inf");
  FunnelFunction f;
  f.kind_ = Kind::kConstant;
  f.phi0_ = phi;
  return f;
}

FunnelFunction FunnelFunction::ExponentiallyShrinking(double r0, double r_inf, double c) {
  const char* name = "ExponentiallyShrinking";
  if (!(r_inf > 0.0) || !std::isfinite(r_inf)) Reject(name, "r_inf", r_inf, "0 < r_inf < inf");
  if (!(r0 >= r_inf) || !std::isfinite(r0)) Reject(name, "r0", r0, "r_inf <= r0 < inf");
  if (!(c >= 0.0) || !std::isfinite(c)) Reject(name, "c", c, "0 <= c < inf");
  FunnelFunction f;
  f.kind_ = Kind::kExponential;
  f.r0_ = r0;
  f.r_inf_ = r_inf;
  f.c_ = c;
  return f;
}

FunnelFunction FunnelFunction::Custom(std::function<double(double)> phi, std::function<double(double)> phi_dot,
                                     std::function<double(double)> phi_ddot) {
  if (!phi) throw std::invalid_argument("FunnelFunction::Custom: parameter phi is empty");
  if (!phi_dot) throw std::invalid_argument("FunnelFunction::Custom: parameter phi_dot is empty");
  FunnelFunction f;
  f.kind_ = Kind::kCustom;
  f.phi_fn_ = std::move(phi);
  f.phi_dot_fn_ = std::move(phi_dot);
  f.phi_ddot_fn_ = std::move(phi_ddot);
  return f;
}

FunnelFunction FunnelFunction::Profile(FunnelProfile profile) {
  FunnelFunction f;
  f.kind_ = Kind::kProfile;
  f.profile_ = std::make_shared<const FunnelProfile>(std::move(profile));
  return f;
}

FunnelFunction FunnelFunction::Profile(std::shared_ptr<const FunnelProfile> profile) {
  if (!profile) throw std::invalid_argument("FunnelFunction::Profile: parameter profile is null");
  FunnelFunction f;
  f.kind_ = Kind::kProfile;
  f.profile_ = std::move(profile);
  return f;
}

double FunnelFunction::phi(double t) const {
  switch (kind_) {
    case Kind::kConstant: return phi0_;
    case Kind::kExponential: return 1.0 / ((r0_ - r_inf_) * std::exp(-c_ * t) + r_inf_);
    case Kind::kCustom: return phi_fn_(t);
    case Kind::kProfile: return profile_->phi(t);
  }
  return phi0_;
}

double FunnelFunction::phi_dot(double t) const {
  switch (kind_) {
    case Kind::kConstant: return 0.0;
    case Kind::kExponential: {
      // phi = 1/r, so phi' = -r'/r^2 with r' = -c (r0 - r_inf) e^{-c t}.
      const double decay = (r0_ - r_inf_) * std::exp(-c_ * t);
      const double r = decay + r_inf_;
      return c_ * decay / (r * r);
    }
    case Kind::kCustom: return phi_dot_fn_(t);
    case Kind::kProfile: return profile_->phi_dot(t);
  }
  return 0.0;
}

double FunnelFunction::phi_ddot(double t) const {
  switch (kind_) {
    case Kind::kConstant: return 0.0;
    case Kind::kExponential: {
      // phi' = c D / r^2 with D = (r0 - r_inf) e^{-c t}, r = D + r_inf, D' = -c D:
      // phi'' = c^2 D (2 D - r) / r^3.
      const double decay = (r0_ - r_inf_) * std::exp(-c_ * t);
      const double r = decay + r_inf_;
      return c_ * c_ * decay * (2.0 * decay - r) / (r * r * r);
    }
    case Kind::kCustom:
      if (!phi_ddot_fn_) throw std::logic_error("FunnelFunction: this custom funnel has no second derivative phi_ddot");
      return phi_ddot_fn_(t);
    case Kind::kProfile: return profile_->phi_ddot(t);
  }
  return 0.0;
}

}  // namespace safedock
