# Sources of the satellite plant (issue 3).
target_sources(safedock_systems PRIVATE)
