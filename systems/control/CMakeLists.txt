# Generic control blocks: funnel control, activation, safety filters, policies.
target_sources(safedock_systems PRIVATE
  trajectory_source.cc
  funnel_function.cc
  funnel_profile.cc
  funnel_violation.cc
  funnel_exit.cc
  funnel_controller.cc
  funnel_blend.cc
  safety_filter.cc
  safety_filter_block.cc
  control_barrier_filter.cc
  activity_recorder.cc
  policy.cc
  zero_policy.cc
  uniform_random_policy.cc
  sampled_policy.cc
  dwell_time_activation.cc
  funnel_monitor.cc
  tracking_error.cc)

