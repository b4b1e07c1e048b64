#include "safedock/planning/funnel_shaping.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "safedock/common/format.h"

namespace safedock {

namespace {

void RequireRange(bool ok, const char* name, double value, const char* expected) {
  if (!ok) {
    throw std::invalid_argument(std::string("ShapeFunnel: ") + name + " = " + FormatForMessage(value) +
                                " is out of range, expected " + expected);
  }
}

void CheckShapingOptions(const FunnelShapingOptions& o, double horizon) {
  const auto finite_positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  RequireRange(finite_positive(o.min_phi), "min_phi", o.min_phi, "0 < min_phi < inf");
  RequireRange(finite_positive(o.max_phi) && o.max_phi >= o.min_phi, "max_phi", o.max_phi, "min_phi <= max_phi < inf");
  RequireRange(finite_positive(o.knot_spacing), "knot_spacing", o.knot_spacing, "0 < knot_spacing < inf [s]");
  RequireRange(finite_positive(o.max_log_rate), "max_log_rate", o.max_log_rate, "0 < max_log_rate < inf [1/s]");
  RequireRange(o.extra_margin >= 0.0 && std::isfinite(o.extra_margin), "extra_margin", o.extra_margin,
               "0 <= extra_margin < inf [m]");
  RequireRange(finite_positive(o.dt), "dt", o.dt, "0 < dt < inf [s]");
  RequireRange(horizon >= 0.0 && std::isfinite(horizon), "horizon", horizon, "0 <= horizon < inf [s]");
}

}  // namespace

FunnelProfile ShapeFunnel(const CollisionWorld& world, const QuinticSpline& reference,
                          const TubeCertificate& certificate, double horizon, const FunnelShapingOptions& o) {
  CheckShapingOptions(o, horizon);
  // The certificate's largest radius per sample (the funnel itself does not enter it).
  const CertificateResult base = certificate.Certify(world, reference, FunnelFunction::Constant(o.max_phi), horizon,
                                                     o.dt, o.bound, o.extra_margin);
  const double t0 = base.t_begin, t1 = base.t_end;
  const int pieces = std::max(1, static_cast<int>(std::lround((t1 - t0) / o.knot_spacing)));
  std::vector<double> times, phis;
  for (int j = 0; j <= pieces; ++j) times.push_back(j == pieces ? t1 : t0 + (t1 - t0) * j / pieces);
  const auto& samples = base.samples;
  for (int j = 0; j <= pieces; ++j) {
    const double lo = times[std::max(0, j - 1)], hi = times[std::min(pieces, j + 1)];
    double radius = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < samples.size(); ++k) {
      // Sample k covers [t_k, t_{k+1}] (the last one: to the horizon, the reference held).
      const double a = samples[k].t, b = k + 1 < samples.size() ? samples[k + 1].t : t1;
      if (b >= lo && a <= hi) radius = std::min(radius, samples[k].largest_radius);
    }
    const double phi = radius > 0.0 ? 1.0 / radius : o.max_phi;
    phis.push_back(std::clamp(phi, o.min_phi, o.max_phi));
  }
  return FunnelProfile(times, LimitFunnelLogRate(times, phis, o.max_log_rate));
}

}  // namespace safedock
