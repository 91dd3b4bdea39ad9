// DS must not allocate per plan. This binary replaces the global operator new to count calls (every
// C++ container allocation goes through it; C libraries such as NLopt use malloc directly), so it
// is kept apart from the main test executable, and not built under sanitizers, which bring their
// own allocator.

#include "catchsim/throws/bench_planners.hpp"
#include "catchsim/planners/planner.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
}

// Every replaceable form, so that no allocation escapes the count and each pair matches; GCC's
// mismatch heuristic does not see that new and delete here are both malloc/free.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace catchsim {
namespace {

TEST(DiscreteSearch, PlansWithoutHeapAllocation) {
  const RobotModel& m = testing::robot();
  // ds+sqp too: its grid and its own SQP polish allocate nothing; only NLopt's SLSQP, which runs
  // when the grid has no catch (none of these throws), does.
  for (const char* spec : {"ds", "ds(0.10,0.10,0.05)", "ds(0.05,0.05,0.01)", "ds:range=auto", "ds+sqp"}) {
    auto planner = make_planner(spec, m);
    std::vector<CatchProblem> problems;
    for (int i = 0; i < 50; ++i) {
      const Throw t = testing::table1_throw(5, static_cast<std::uint64_t>(i));
      CatchProblem p;
      p.ball = BallParabola::ballistic(t.p, t.v);
      p.q0 = m.q_start;
      problems.push_back(p);
    }
    int successes = 0;
    const long before = g_allocations.load();
    for (const CatchProblem& p : problems) successes += planner->plan(p).status == PlanStatus::Success;
    EXPECT_EQ(g_allocations.load() - before, 0) << spec;
    EXPECT_GT(successes, 40) << spec;
  }
}

}  // namespace
}  // namespace catchsim
