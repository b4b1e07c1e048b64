# Sources of the docking loop (issue 4).
target_sources(safedock_diagrams PRIVATE
  docking_scenario.cc
  docking_diagram.cc
  docking_episode.cc
  reference_file.cc)
