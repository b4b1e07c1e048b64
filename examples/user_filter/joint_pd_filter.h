#pragma once
// The worked example of docs/control.md ("Writing a safety filter"): a user's safety
// filter in ~30 lines, and its registration. Near the funnel's boundary it blends the
// learner's joint inputs into a PD pull back toward the reference; the body inputs
// pass through.
#include <algorithm>
#include <string>

#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/control/safety_filter.h"

namespace safedock::example {

class JointPdFilter final : public SafetyFilter {
 public:
  // phi: the funnel; kp [1/s^2], kd [1/s]: the PD gains on the joint error.
  JointPdFilter(FunnelFunction phi, double kp, double kd) : phi_(std::move(phi)), kp_(kp), kd_(kd) {}
  std::string name() const override { return "joint_pd"; }
  int state_size() const override { return 18; }
  int output_size() const override { return 9; }
  int input_size() const override { return 9; }

  double Filter(const SafetyFilterInput& in, Eigen::Ref<Eigen::VectorXd> u) const override {
    u = in.u_rl;
    const double e1 = phi_.phi(in.time) * (in.y - in.y_ref).norm();  // 0 at the reference, 1 at the boundary
    const double w = std::clamp((e1 - 0.5) / 0.3, 0.0, 1.0);           // 0 inside |e1| < 0.5, 1 beyond 0.8
    if (w == 0.0) return 0.0;
    for (int i = 6; i < 9; ++i) {  // the joints: u7..9 are their accelerations
      const double pd = in.y_ref_ddot[i] - kp_ * (in.y[i] - in.y_ref[i]) - kd_ * (in.y_dot[i] - in.y_ref_dot[i]);
      u[i] = (1.0 - w) * in.u_rl[i] + w * pd;
    }
    return w;
  }

 private:
  FunnelFunction phi_;
  double kp_, kd_;
};

// Registers JointPdFilter as "joint_pd" (settings kp, kd) in the global
// SafetyLayerRegistry: then `safety_filter: {kind: joint_pd, kp: 4}` in a scenario
// file, `--filter joint_pd` or Python's safety_filter = "joint_pd" choose it.
void RegisterJointPdFilter();

}  // namespace safedock::example
