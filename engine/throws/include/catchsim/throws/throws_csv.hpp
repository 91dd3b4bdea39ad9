#pragma once
/// The throws CSV: what `catchsim throws --out` writes and `bench-planners --throws-file` reads.
/// A header names the columns, in any order: px, py, pz, vx, vy, vz are required (the ball's
/// state in the world at t = 0, m and m/s); index, aim_x, aim_y, aim_z and flight_time may come
/// along and are not needed to read the throws; any other column is refused.

#include "catchsim/throws/throws.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace catchsim {

/// Throws 0..count-1 of the distribution for `seed`, with their aim point and flight time.
void write_throws_csv(const std::string& path, const ThrowDistribution& d, std::uint64_t seed, int count);
/// InputError listing the bad lines by number ("F:3: column pz: 'x' is not a finite number").
std::vector<Throw> read_throws_csv(const std::string& path);

}  // namespace catchsim
