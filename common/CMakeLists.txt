safedock_object_library(safedock_common
  atomic_file.cc
  csv.cc)
