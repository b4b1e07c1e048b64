# Sources of the satellite plant (issue 3).
target_sources(safedock_systems PRIVATE
  satellite_parameters.cc
  satellite_dynamics.cc
  high_gain_check.cc
  satellite_plant.cc)
