#pragma once
/// The throws CSV: what `catchsim throws --out` writes and `bench-planners --throws-file`,
/// `campaign --throws-file` and `run --throws-file` read. A header names the columns, in any
/// order: px, py, pz, vx, vy, vz are required (the ball's state in the world at t = 0, m and m/s);
/// index, aim_x, aim_y, aim_z and flight_time may come along; any other column is refused. Row k
/// (from 0, after the header) is throw k: an index column is not read.

#include "catchsim/throws/throws.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace catchsim {

/// Throws 0..count-1 of the distribution for `seed`, with their aim point and flight time.
void write_throws_csv(const std::string& path, const ThrowDistribution& d, std::uint64_t seed, int count);
/// InputError listing the bad lines by number ("F:3: column pz: 'x' is not a finite number").
/// Each throw's aim and flight time are the file's when it has all of aim_x, aim_y, aim_z and
/// flight_time (finite, the time > 0); else the drag-free flight's closest approach to `target`
/// (the robot's start catch point) within 5 s, and the time of it.
std::vector<ResolvedThrow> read_throws_csv(const std::string& path, const Eigen::Vector3d& target);
/// The drag-free flight's closest approach to `target` within [0, horizon] s: aim and flight time.
void closest_approach(ResolvedThrow& t, const Eigen::Vector3d& target, double horizon = 5.0);

}  // namespace catchsim
