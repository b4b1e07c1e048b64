# Tests of common/: one executable for all of them.
safedock_add_test(common_test
  crc32_test.cc
  atomic_file_test.cc)
