#include "safedock/learning/rl/process_group.h"

#include <stdexcept>

namespace safedock::rl {

IndexRange ContiguousShare(int n, int rank, int size) {
  if (n < 0 || size < 1 || rank < 0 || rank >= size) {
    throw std::invalid_argument("ContiguousShare: " + std::to_string(n) + " items, rank " + std::to_string(rank) +
                                " of " + std::to_string(size));
  }
  const int base = n / size, extra = n % size;
  IndexRange r;
  r.begin = rank * base + (rank < extra ? rank : extra);
  r.end = r.begin + base + (rank < extra ? 1 : 0);
  return r;
}

}  // namespace safedock::rl
