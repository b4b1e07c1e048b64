safedock_object_library(safedock_common
  atomic_file.cc
  crc32.cc
  csv.cc
  thread_pool.cc
  trajectories/quintic_spline.cc
  trajectories/reference_file.cc)
