# The docking application's blocks and its reference: DockingRewardSignals,
# PaperReference, the adversaries of `safedock verify`.
target_sources(safedock_systems PRIVATE
  paper_reference.cc
  docking_reward_signals.cc
  satellite_acceleration_model.cc
  greedy_adversary_policy.cc
  action_sequence_policy.cc
  clearance_monitor.cc)
