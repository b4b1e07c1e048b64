# Gymnasium's Pendulum-v1, the learning code's validation plant (issue 5).
target_sources(safedock_systems PRIVATE gym_pendulum.cc)
