// A World out of memory part way: Bullet's allocations fail one at a time, at every allocation
// of the World's construction and at a range of them in the steps of a ball landing in the cup.
// Each failure reaches the caller as std::bad_alloc, and the World is destroyed without a fault
// (a campaign then ends that trial with a message and goes on; tests/faults_test.sh does the same
// under ulimit -v, where the failures fall wherever the address space runs out).
#include "catchsim/sim/world.hpp"
#include "catchsim/robot/controller.hpp"
#include "test_support.hpp"

#include <LinearMath/btAlignedAllocator.h>

#include <gtest/gtest.h>

// GCC says so with a macro, clang with __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define CATCHSIM_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CATCHSIM_TEST_ASAN 1
#endif
#endif
#if defined(CATCHSIM_TEST_ASAN)
#include <sanitizer/lsan_interface.h>
#endif

#include <cstdlib>
#include <new>

namespace catchsim {
namespace {

/// Allocations left before the next one fails (-1: none fails).
long allocations_left = -1;

/// As the World's own allocator (a null from malloc is bad_alloc), and failing on cue.
void* failing_alloc(std::size_t size) {
  if (allocations_left >= 0 && allocations_left-- == 0) throw std::bad_alloc();
  void* p = std::malloc(size);
  if (p == nullptr && size > 0) throw std::bad_alloc();
  return p;
}

/// A World with the ball set down in the cup, and the PD command that holds the arm.
struct Landing {
  TrialConfig c;
  RobotDescription d;
  Landing() {
    testing::use_ball_and_cup(c);
    d = testing::robot_with_cup(c);
  }
  void set_down(World& w) const {
    const Eigen::Isometry3d X_WC = w.link_frame(d.link_index("cup"));
    w.set_ball_state(X_WC * Eigen::Vector3d(0, 0, c.cup.shape.bottom + 0.05), -1.0 * X_WC.linear().col(2));
  }
  void step(World& w) const {
    const RobotModel& m = testing::robot();
    w.command_velocities(pd_velocity_command(m, PdGains{}, m.q_start, JointVector::Zero(), w.joint_positions(),
                                             w.joint_velocities()));
    w.step();
  }
};

TEST(WorldMemory, AnAllocationFailingAnywhereIsBadAllocAndTheWorldGoesCleanly) {
  const Landing landing;
#if defined(CATCHSIM_TEST_ASAN)
  // Bullet strands what it had allocated when a later allocation of the same operation fails (a
  // manifold made but not yet listed, say): its leaks, which LeakSanitizer would report here.
  const __lsan::ScopedDisabler bullets_own;
#endif
  // The World installs its allocator once; this one replaces it.
  { World first(landing.d, testing::robot(), landing.c.world); }
  btAlignedAllocSetCustom(failing_alloc, std::free);
  long construction = 0;
  for (;; ++construction) {
    allocations_left = construction;
    try {
      World w(landing.d, testing::robot(), landing.c.world);
      allocations_left = -1;
      break;
    } catch (const std::bad_alloc&) {
    }
  }
  // How many allocations 60 steps of the landing make, then each of them failing in turn.
  long stepping = 0;
  {
    World w(landing.d, testing::robot(), landing.c.world);
    landing.set_down(w);
    allocations_left = 1L << 40;
    const long start = allocations_left;
    for (int k = 0; k < 60; ++k) landing.step(w);
    stepping = start - allocations_left;
    allocations_left = -1;
  }
  long failed_steps = 0;
  for (long n = 0; n < stepping; ++n) {
    World w(landing.d, testing::robot(), landing.c.world);
    landing.set_down(w);
    allocations_left = n;
    try {
      for (int k = 0; k < 60; ++k) landing.step(w);
    } catch (const std::bad_alloc&) {
      ++failed_steps;
    }
    allocations_left = -1;
  }
  std::printf("a World's construction makes %ld of Bullet's allocations, 60 steps of a landing %ld: each failed in "
              "turn\n",
              construction, stepping);
  EXPECT_GT(construction, 10);
  EXPECT_GT(stepping, 0) << "the landing's contact allocates";
  EXPECT_EQ(failed_steps, stepping);
}

}  // namespace
}  // namespace catchsim
