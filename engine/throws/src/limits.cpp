#include "catchsim/throws/limits.hpp"

#include <algorithm>
#include <thread>

namespace catchsim {

int hardware_threads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

int worker_threads(int requested, std::size_t work) {
  const int machine = hardware_threads();
  const int wanted = requested > 0 ? std::min(requested, machine) : machine;
  return static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(wanted), work)));
}

}  // namespace catchsim
