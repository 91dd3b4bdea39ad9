// The outcome classifier on its own: a pure function of the facts a trial gathered.
#include "catchsim/sim/trial.hpp"

#include <gtest/gtest.h>

namespace catchsim {
namespace {

OutcomeFacts planned_and_missed() {
  OutcomeFacts f;
  f.plans = 3;
  f.closest_distance = 0.2;
  f.closest_to_reference = 0.2;
  return f;
}

TEST(Outcome, EachFactDecidesInItsOrder) {
  const CupShape cup;  // inner radius 0.05 m
  OutcomeFacts f = planned_and_missed();
  EXPECT_EQ(classify_outcome(f, cup), Outcome::Missed);

  f = planned_and_missed();
  f.closest_to_reference = 0.01;  // the references met the ball, the cup did not
  EXPECT_EQ(classify_outcome(f, cup), Outcome::Late);
  f.closest_distance = 0.04;  // the cup got there too: not late, just not caught
  EXPECT_EQ(classify_outcome(f, cup), Outcome::Missed);

  f = planned_and_missed();
  f.closest_to_reference = 0.01;
  f.hit_cup_outside = true;
  EXPECT_EQ(classify_outcome(f, cup), Outcome::HitRim);
  f.was_inside = true;
  EXPECT_EQ(classify_outcome(f, cup), Outcome::BouncedOut);
  f.plans = 0;
  EXPECT_EQ(classify_outcome(f, cup), Outcome::NoPlan);
  f.numerical_failure = true;
  EXPECT_EQ(classify_outcome(f, cup), Outcome::NumericalFailure);
  f.held = true;
  EXPECT_EQ(classify_outcome(f, cup), Outcome::Caught);
}

TEST(Outcome, ATrialAnActionDroveIsNeverNoPlanNorLate) {
  const CupShape cup;
  OutcomeFacts f;
  f.acted = true;
  f.closest_distance = 0.2;
  f.closest_to_reference = 0.01;  // the start pose held as the references, met by chance
  EXPECT_EQ(classify_outcome(f, cup), Outcome::Missed);
  f.hit_cup_outside = true;
  EXPECT_EQ(classify_outcome(f, cup), Outcome::HitRim);
  f.held = true;
  EXPECT_EQ(classify_outcome(f, cup), Outcome::Caught);
}

TEST(Outcome, LateIsMeasuredAgainstTheCupsRadius) {
  OutcomeFacts f = planned_and_missed();
  f.closest_to_reference = 0.06;
  CupShape cup;
  EXPECT_EQ(classify_outcome(f, cup), Outcome::Missed);
  cup.inner_radius = 0.07;
  EXPECT_EQ(classify_outcome(f, cup), Outcome::Late);
}

TEST(Outcome, NamesAreTheRecordedOnes) {
  const std::pair<Outcome, const char*> names[] = {
      {Outcome::Caught, "caught"},   {Outcome::NoPlan, "no_plan"},        {Outcome::Late, "late"},
      {Outcome::HitRim, "hit_rim"},  {Outcome::BouncedOut, "bounced_out"}, {Outcome::Missed, "missed"},
      {Outcome::NumericalFailure, "numerical_failure"}};
  for (const auto& [o, name] : names) EXPECT_STREQ(to_string(o), name);
}

}  // namespace
}  // namespace catchsim
