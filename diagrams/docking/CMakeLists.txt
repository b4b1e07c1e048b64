# The docking application's diagrams: the scenario, the guarded loop, episodes.
target_sources(safedock_diagrams PRIVATE
  docking_scenario.cc
  docking_diagram.cc
  docking_episode.cc
  docking_verification.cc
  verification_summary.cc
  verification_episode_file.cc)
