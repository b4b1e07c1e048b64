# The docking application's diagrams: the scenario, the guarded loop, episodes.
target_sources(safedock_diagrams PRIVATE
  docking_scenario.cc
  safety_filter_choice.cc
  safety_layer.cc
  safety_layer_registry.cc
  safety_filter_layer.cc
  funnel_layers.cc
  control_barrier_layer.cc
  no_safety_layer.cc
  docking_episode_driver.cc
  docking_diagram.cc
  docking_episode.cc
  docking_verification.cc
  verification_summary.cc
  verification_episode_file.cc
  verification_report.cc
  docking_episode_figures.cc
  docking_summary.cc)
