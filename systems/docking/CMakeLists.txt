# The docking application's blocks and its reference: DockingRewardSignals,
# PaperReference.
target_sources(safedock_systems PRIVATE
  paper_reference.cc
  docking_reward_signals.cc
  satellite_acceleration_model.cc)
