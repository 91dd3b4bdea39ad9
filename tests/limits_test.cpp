// Every number a user can write into a file catchsim reads has a finite envelope: the JSON schema
// of each file's field list (what the strict reader enforces) bounds it on both sides.

#include "catchsim/experiments/store.hpp"
#include "catchsim/experiments/sweep.hpp"
#include "catchsim/throws/throws.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace catchsim {
namespace {

using nlohmann::json;

/// The paths of numbers in the schema with no lower or no upper bound.
void unbounded(const json& schema, const std::string& path, std::vector<std::string>& out) {
  const std::string type = schema.value("type", "");
  if (type == "number" || type == "integer") {
    const bool lo = schema.contains("minimum") || schema.contains("exclusiveMinimum");
    const bool hi = schema.contains("maximum") || schema.contains("exclusiveMaximum");
    if (!lo || !hi) out.push_back(path + (lo ? " (no maximum)" : hi ? " (no minimum)" : " (no bounds)"));
  }
  if (schema.contains("items")) unbounded(schema["items"], path + "[]", out);
  if (schema.contains("properties"))
    for (const auto& [key, sub] : schema["properties"].items()) unbounded(sub, path.empty() ? key : path + "." + key, out);
}

template <class T>
std::vector<std::string> unbounded_fields(T value) {
  std::vector<std::string> out;
  unbounded(json::parse(fields::json_schema(fields::of(value), "t")), "", out);
  return out;
}

TEST(Limits, EveryNumberOfAScenarioFileIsBounded) {
  EXPECT_THAT(unbounded_fields(Scenario{}), ::testing::IsEmpty());
}

TEST(Limits, EveryNumberOfAThrowDistributionOfEveryKindIsBounded) {
  for (const auto kind : {ThrowDistribution::Kind::Thrower, ThrowDistribution::Kind::SphereArrival,
                          ThrowDistribution::Kind::SphereThrow}) {
    ThrowDistribution d;
    d.kind = kind;
    EXPECT_THAT(unbounded_fields(d), ::testing::IsEmpty()) << static_cast<int>(kind);
  }
}

TEST(Limits, EveryNumberOfAThrowIsBounded) { EXPECT_THAT(unbounded_fields(Throw{}), ::testing::IsEmpty()); }

TEST(Limits, AThrowOutsideTheEnvelopeIsRefusedNamingTheValue) {
  try {
    check_ball_envelope(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 1e308, 0), "throw 4");
    FAIL() << "accepted a ball at 1e308 m/s";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "throw 4: v[1] must be in [-100, 100] m/s, got 1e+308");
  }
  EXPECT_THROW(check_ball_envelope(Eigen::Vector3d(0, 0, NAN), Eigen::Vector3d::Zero(), "t"), InputError);
  EXPECT_NO_THROW(check_ball_envelope(Eigen::Vector3d(-100, 100, 0), Eigen::Vector3d(100, -100, 0), "t"));
}

}  // namespace
}  // namespace catchsim
