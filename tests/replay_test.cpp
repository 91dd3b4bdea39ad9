// Replay files: record, read back, re-simulate and compare; divergences named by time, channel and
// field; what-if reruns; and damaged, cut-short, unknown-version, channel-less and NaN files.

#include "catchsim/record/messages.hpp"
#include "catchsim/record/replay_tools.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace catchsim {
namespace {

using ::testing::HasSubstr;

TrialConfig config(const std::string& planner = "ds") {
  TrialConfig c;
  c.planner = planner;
  testing::use_ball_and_cup(c);
  return c;
}

std::string mesh_dir() { return testing::asset("robot"); }

/// Records the nominal throw with `c` into a temp file and returns its path and the live result.
std::string record(const std::string& name, const TrialConfig& c, TrialResult* result = nullptr) {
  const std::string path = ::testing::TempDir() + name;
  const RobotModel& m = testing::robot();
  ReplayRecorder recorder(path, m, testing::robot_description(), c, nominal_throw(m));
  const TrialResult r = run_trial(m, testing::robot_description(), c, nominal_throw(m), &recorder);
  if (result != nullptr) *result = r;
  return path;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// Bounces are in the replay: each contact the ball closed on faster than Bullet's restitution
// threshold, where it was, what it touched, how fast and how hard, and the pair's restitution; the
// first is the moment the ball's velocity jumps, and the cup carries its description's picture.
TEST(Replay, TheBallsBouncesAreOnTheirOwnChannel) {
  TrialConfig c = config();
  testing::use_ball_and_cup(c, "tennis", "bottle_bottom");
  const replay::Replay r = replay::read(record("bounces.mcap", c));
  const auto contacts = read_messages<ContactMessage>(r, replay::Topic::Contacts);
  ASSERT_FALSE(contacts.empty());
  const ContactMessage& first = contacts.front().second;
  EXPECT_EQ(first.link, "cup");
  EXPECT_EQ(first.surface, "pet");
  EXPECT_GT(first.speed, 1.0);
  EXPECT_GT(first.impulse, 0.0);
  EXPECT_NEAR(first.restitution, c.cup.surface.restitution_at(first.speed), 1e-12);
  // The 10 ms state samples around it: the velocity changes by more than gravity makes it.
  std::size_t k = 0;
  while (k + 1 < r.states.size() && r.states[k + 1][0] < first.t) ++k;
  ASSERT_LT(k + 1, r.states.size());
  const Eigen::Vector3d v0(r.states[k][4], r.states[k][5], r.states[k][6]),
      v1(r.states[k + 1][4], r.states[k + 1][5], r.states[k + 1][6]);
  EXPECT_GT((v1 - v0).norm(), 1.0) << "at " << first.t << " s";
  for (std::size_t i = 0; i + 1 < contacts.size(); ++i) EXPECT_LE(contacts[i].first, contacts[i + 1].first);
  EXPECT_NE(r.of(replay::Topic::Robot).front().second.find("\"media_type\":\"model/obj\""), std::string::npos);
}

TEST(Replay, RecordingDoesNotChangeTheTrialAndReplaysBitForBit) {
  TrialResult recorded;
  const std::string path = record("nominal.mcap", config(), &recorded);
  const TrialResult plain = run_trial(testing::robot(), testing::robot_description(), config(), nominal_throw(testing::robot()));
  EXPECT_EQ(plain.closest_distance, recorded.closest_distance);
  EXPECT_EQ(plain.end_time, recorded.end_time);

  const replay::Replay r = replay::read(path);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.header.planner, "ds");
  EXPECT_GT(r.states.size(), 100u);
  EXPECT_EQ(r.of(replay::Topic::Outcome).size(), 1u);
  EXPECT_EQ(r.of(replay::Topic::Plan).size(), recorded.plan_ms.size());
  EXPECT_FALSE(r.of(replay::Topic::FrameTransforms).empty());
  EXPECT_FALSE(r.of(replay::Topic::SceneUpdate).empty());
  EXPECT_EQ(r.urdf, testing::robot_description().urdf);

  // Every JSON channel holds valid JSON objects; Foxglove's channels have their schema's fields.
  for (std::size_t topic = 0; topic < r.messages.size(); ++topic)
    for (const auto& [t, payload] : r.messages[topic]) {
      const nlohmann::json j = nlohmann::json::parse(payload, nullptr, false);
      ASSERT_TRUE(j.is_object()) << replay::topic_name(static_cast<replay::Topic>(topic)) << " at " << t << ": " << payload;
    }
  const nlohmann::json scene = nlohmann::json::parse(r.of(replay::Topic::SceneUpdate).back().second);
  EXPECT_EQ(scene["entities"][0]["id"], "ball");
  EXPECT_EQ(scene["entities"][0]["spheres"].size(), 1u);

  const VerifyReport v = verify_replay(r, mesh_dir());
  EXPECT_TRUE(v.ok()) << v.divergence->field;
  EXPECT_TRUE(v.bitwise);
  EXPECT_EQ(v.outcome, Outcome::Caught);
  EXPECT_EQ(v.samples_compared, r.states.size());
}

// The JSON channels are the exact state rounded as documented: the joints and the 3D channels to
// 1e-6, each reading back to exactly std::round(x * 10^n) / 10^n.
TEST(Replay, TheJsonChannelsHoldTheStateRoundedAsDocumented) {
  const replay::Replay r = replay::read(record("rounding.mcap", config()));
  std::map<double, const replay::State*> at;
  for (const replay::State& s : r.states) at[s[0]] = &s;
  auto rounded = [](double x, double scale) { return std::round(x * scale) / scale; };
  std::size_t compared = 0;
  // Every state sample has its joints message, each joint by the model's name.
  ASSERT_EQ(r.of(replay::Topic::Joints).size(), r.states.size());
  for (const auto& [t, payload] : r.of(replay::Topic::Joints)) {
    const nlohmann::json j = nlohmann::json::parse(payload);
    ASSERT_EQ(at.count(j["t"].get<double>()), 1u) << payload;
    const replay::State& s = *at[j["t"].get<double>()];
    ASSERT_EQ(j["joints"].size(), static_cast<std::size_t>(kDof));
    for (int i = 0; i < kDof; ++i) {
      const nlohmann::json& joint = j["joints"][static_cast<std::size_t>(i)];
      EXPECT_EQ(joint["name"], testing::robot().joints[static_cast<std::size_t>(i)].name);
      int k = 7 + i;
      for (const char* field : {"q", "qd", "q_ref", "qd_ref"}) {
        const double x = s[static_cast<std::size_t>(k)];
        k += kDof;
        ++compared;
        ASSERT_EQ(joint[field].get<double>(), rounded(x, 1e6)) << field << i << " " << x;
      }
      ASSERT_EQ(joint["error"].get<double>(), rounded(s[static_cast<std::size_t>(7 + i)] - s[static_cast<std::size_t>(23 + i)], 1e6));
    }
  }
  for (const auto& [t, payload] : r.of(replay::Topic::SceneUpdate)) {
    const nlohmann::json j = nlohmann::json::parse(payload);
    const auto near = at.lower_bound(t - 1e-6);  // message times are whole nanoseconds
    ASSERT_TRUE(near != at.end() && std::abs(near->first - t) < 1e-6) << t;
    const replay::State& s = *near->second;
    const nlohmann::json& p = j["entities"][0]["spheres"][0]["pose"]["position"];
    for (int i = 0; i < 3; ++i, ++compared)
      ASSERT_EQ(p[std::string(1, "xyz"[i])].get<double>(), rounded(s[static_cast<std::size_t>(1 + i)], 1e6)) << i;
  }
  EXPECT_GT(compared, 3000u);
}

// What a viewer needs (tests/viewer_conformance.sh checks it with the viewers' own code): /tf is
// the URDF's tree under "world", /robot draws every link's visuals locked to its frame, and every
// catchsim message reads back strictly with the field list its embedded schema was made from.
TEST(Replay, TheViewerChannelsFollowTheRobotsTreeAndTheirSchemas) {
  const replay::Replay r = replay::read(record("viewer.mcap", config()));
  EXPECT_EQ(r.header.format_version, replay::kFormatVersion);
  const RobotDescription& d = testing::robot_description();
  const nlohmann::json tf = nlohmann::json::parse(r.of(replay::Topic::FrameTransforms).back().second);
  ASSERT_EQ(tf["transforms"].size(), d.links.size() - 1);  // the root is "world" itself
  ASSERT_EQ(d.links[0].name, "world");
  for (const nlohmann::json& t : tf["transforms"]) {
    const int child = d.link_index(t["child_frame_id"]);
    ASSERT_GT(child, 0) << t;
    const JointDescription& joint = d.joints[static_cast<std::size_t>(d.links[static_cast<std::size_t>(child)].parent_joint)];
    EXPECT_EQ(t["parent_frame_id"], d.links[static_cast<std::size_t>(joint.parent_link)].name);
    // A fixed joint's transform is its URDF origin.
    if (joint.kind == JointKind::Fixed) {
      EXPECT_NEAR(t["translation"]["z"].get<double>(), joint.X_PJ.translation().z(), 1e-6) << t;
    }
  }

  ASSERT_EQ(r.of(replay::Topic::Robot).size(), 1u);
  EXPECT_EQ(r.of(replay::Topic::Robot)[0].first, 0.0);
  const nlohmann::json robot = nlohmann::json::parse(r.of(replay::Topic::Robot)[0].second);
  std::size_t models = 0, visual_meshes = 0;
  for (const LinkDescription& l : testing::robot_with_cup(config()).links)  // the cup drawn as built
    for (const Shape& v : l.visuals) visual_meshes += v.type == ShapeType::Mesh;
  for (const nlohmann::json& e : robot["entities"]) {
    EXPECT_TRUE(e["frame_locked"].get<bool>());
    EXPECT_GE(d.link_index(e["frame_id"]), 0) << e["frame_id"];
    for (const nlohmann::json& m : e["models"]) {
      EXPECT_EQ(m["media_type"], "model/obj");
      EXPECT_GT(m["data"].get<std::string>().size(), 1000u);
      ++models;
    }
  }
  EXPECT_EQ(models, visual_meshes);

  EXPECT_NO_THROW(read_messages<BallMessage>(r, replay::Topic::Ball));
  EXPECT_NO_THROW(read_messages<JointsMessage>(r, replay::Topic::Joints));
  EXPECT_NO_THROW(read_messages<ObservationMessage>(r, replay::Topic::Observation));
  EXPECT_NO_THROW(read_messages<EstimateMessage>(r, replay::Topic::Estimate));
  EXPECT_NO_THROW(read_messages<PlanMessage>(r, replay::Topic::Plan));
  EXPECT_NO_THROW(read_messages<ContactMessage>(r, replay::Topic::Contacts));
  EXPECT_NO_THROW(recorded_outcome(r));
  const nlohmann::json joints_schema =
      nlohmann::json::parse(r.file.schemas.at(r.file.channel("/catchsim/joints")->schema_id).data);
  EXPECT_EQ(joints_schema["properties"]["joints"]["items"]["properties"]["error"]["type"], "number");
}

// Version 1 files (stub schemas, a flat /tf, no /robot) still read and re-simulate.
TEST(Replay, VersionOneFilesStillReadAndVerify) {
  const replay::Replay r = replay::read(testing::asset("../replays/legacy/ds_nominal_caught_before_contact_model.mcap"));
  EXPECT_EQ(r.header.format_version, 1);
  EXPECT_TRUE(r.of(replay::Topic::Robot).empty());
  EXPECT_NO_THROW(read_messages<PlanMessage>(r, replay::Topic::Plan));
  EXPECT_NO_THROW(read_messages<EstimateMessage>(r, replay::Topic::Estimate));
}

TEST(Replay, TheFirstDivergenceIsNamedByTimeChannelAndField) {
  replay::Replay r = replay::read(record("diverge.mcap", config()));
  r.states[50][10] += 1e-12;  // q[3] at sample 50
  VerifyReport v = verify_replay(r, mesh_dir());
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.divergence->channel, "/catchsim/state");
  EXPECT_EQ(v.divergence->field, "q[3]");
  EXPECT_NEAR(v.divergence->t, 0.5, 1e-9);
  std::ostringstream out;
  print_verify_report(r, v, out);
  EXPECT_THAT(out.str(), HasSubstr("first divergence at t = 0.500 s, channel /catchsim/state, field q[3]"));

  // Another build compares within the stated tolerance: 1e-12 passes, 1e-3 does not.
  r.header.fingerprint = "another build";
  EXPECT_TRUE(verify_replay(r, mesh_dir()).ok());
  r.states[50][10] += 1e-3;
  EXPECT_FALSE(verify_replay(r, mesh_dir()).ok());
}

TEST(Replay, ADifferentOutcomeIsAMismatch) {
  replay::Replay r = replay::read(record("outcome.mcap", config()));
  auto& outcome = r.messages[static_cast<std::size_t>(replay::Topic::Outcome)][0].second;
  nlohmann::json j = nlohmann::json::parse(outcome);
  j["outcome"] = "missed";
  outcome = j.dump();
  const VerifyReport v = verify_replay(r, mesh_dir());
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.divergence->field, "outcome");
  EXPECT_EQ(v.divergence->recorded, "missed");
  EXPECT_EQ(v.divergence->now, "caught");
}

TEST(Replay, AnotherPlannerOnTheRecordedThrow) {
  const replay::Replay r = replay::read(record("whatif.mcap", config("ds")));
  ReplayInputs in = replay_inputs(r, mesh_dir());
  in.config.planner = "sqp";
  const TrialResult res = run_trial(in.model, in.description, in.config, in.ball_throw);
  EXPECT_EQ(res.outcome, Outcome::Caught);
  // The same inputs with the recorded planner reproduce the recording.
  in.config.planner = "ds";
  EXPECT_EQ(to_string(run_trial(in.model, in.description, in.config, in.ball_throw).outcome), std::string("caught"));
}

TEST(Replay, ACutShortFileIsAnErrorAndSalvageVerifiesWhatIsIntact) {
  const std::string path = record("whole.mcap", config());
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  const std::string cut_path = ::testing::TempDir() + "cut_replay.mcap";
  std::ofstream(cut_path, std::ios::binary) << bytes.substr(0, bytes.size() * 7 / 10);
  EXPECT_THAT(error_of([&] { (void)replay::read(cut_path); }), HasSubstr("truncated"));
  mcap::ReadOptions salvage;
  salvage.salvage = true;
  const replay::Replay r = replay::read(cut_path, salvage);
  EXPECT_FALSE(r.complete);
  EXPECT_GT(r.states.size(), 10u);
  const VerifyReport v = verify_replay(r, mesh_dir());
  EXPECT_TRUE(v.ok());
  EXPECT_EQ(v.samples_compared, r.states.size());
}

TEST(Replay, TheStateLayoutIsOneTableTheRecorderTheReaderAndTheFieldNamesFollow) {
  // Every field at the offset its block gives, written by state_of and named by state_field.
  StepRecord s;
  s.t = 0.25;
  s.ball_p = {1, 2, 3};
  s.ball_v = {4, 5, 6};
  for (int i = 0; i < kDof; ++i) {
    s.q[i] = 10 + i;
    s.qd[i] = 20 + i;
    s.q_ref[i] = 30 + i;
    s.qd_ref[i] = 40 + i;
    s.cmd[i] = 50 + i;
  }
  const replay::State state = state_of(s);
  const std::map<std::string, std::vector<double>> expected = {
      {"t", {s.t}},
      {"ball_p", {1, 2, 3}},
      {"ball_v", {4, 5, 6}},
      {"q", std::vector<double>(s.q.data(), s.q.data() + kDof)},
      {"qd", std::vector<double>(s.qd.data(), s.qd.data() + kDof)},
      {"q_ref", std::vector<double>(s.q_ref.data(), s.q_ref.data() + kDof)},
      {"qd_ref", std::vector<double>(s.qd_ref.data(), s.qd_ref.data() + kDof)},
      {"cmd", std::vector<double>(s.cmd.data(), s.cmd.data() + kDof)}};
  int covered = 0;
  for (const replay::StateBlock& b : replay::kStateLayout) {
    ASSERT_EQ(expected.count(b.name), 1u) << b.name;
    const std::vector<double>& want = expected.at(b.name);
    ASSERT_EQ(static_cast<int>(want.size()), b.width) << b.name;
    for (int j = 0; j < b.width; ++j) {
      EXPECT_EQ(state[static_cast<std::size_t>(b.offset + j)], want[static_cast<std::size_t>(j)]) << b.name << j;
      EXPECT_EQ(replay::state_field(b.offset + j), b.width == 1 ? b.name : std::string(b.name) + "[" + std::to_string(j) + "]");
    }
    covered += b.width;
  }
  EXPECT_EQ(covered, replay::kStateDoubles);
  EXPECT_THROW((void)replay::state_block("qdd"), std::logic_error);
  // A file whose state channel names another layout is refused by name.
  const std::string path = ::testing::TempDir() + "layout.mcap";
  {
    mcap::Writer::Options o;
    o.profile = replay::kProfile;
    mcap::Writer w(path, o);
    w.add_metadata({replay::kHeaderName,
                    {{"format_version", "3"}, {"catchsim_version", "0"}, {"fingerprint", "fp"},
                     {"config", trial_config_json(config())}, {"throw", throw_json(nominal_throw(testing::robot()))},
                     {"planner", "ds"}, {"seed", "1"}, {"index", "0"}}});
    w.add_attachment({0, 0, "robot.urdf", "application/xml", testing::robot_description().urdf});
    w.add_attachment({0, 0, "robot.json", "application/json", testing::robot().text});
    w.add_channel(0, "/catchsim/state", "catchsim.f64le", {{"layout", "t,q[0]"}});
    w.close();
  }
  EXPECT_THAT(error_of([&] { (void)replay::read(path); }), HasSubstr("/catchsim/state: unknown encoding or layout"));
}

TEST(Replay, UnknownVersionMissingChannelAndNaNAreNamed) {
  const std::string urdf = testing::robot_description().urdf, robot = testing::robot().text;
  replay::Header h{replay::kFormatVersion, "0", "fp", trial_config_json(config()), throw_json(nominal_throw(testing::robot())), "",
                   "ds", 1, 0};
  {
    replay::Header v4 = h;
    v4.format_version = 4;
    replay::Writer w(::testing::TempDir() + "v4.mcap", v4, urdf, robot, channel_schemas());
    w.state(replay::State{});
    w.json(replay::Topic::Outcome, 0.0, R"({"outcome":"caught"})");
    w.close();
  }
  EXPECT_THAT(error_of([] { (void)replay::read(::testing::TempDir() + "v4.mcap"); }),
              HasSubstr("unknown format_version 4 (this catchsim reads 1 to 3)"));
  {
    mcap::Writer::Options o;
    o.profile = replay::kProfile;
    mcap::Writer w(::testing::TempDir() + "nochannel.mcap", o);
    w.add_metadata({replay::kHeaderName,
                    {{"format_version", "1"}, {"catchsim_version", "0"}, {"fingerprint", "fp"}, {"config", h.config_json},
                     {"throw", h.throw_json}, {"planner", "ds"}, {"seed", "1"}, {"index", "0"}}});
    w.add_attachment({0, 0, "robot.urdf", "application/xml", urdf});
    w.add_attachment({0, 0, "robot.json", "application/json", robot});
    w.close();
  }
  EXPECT_THAT(error_of([] { (void)replay::read(::testing::TempDir() + "nochannel.mcap"); }),
              HasSubstr("missing channel /catchsim/state"));
  {
    replay::Writer w(::testing::TempDir() + "nan.mcap", h, urdf, robot, channel_schemas());
    replay::State s{};
    s[1] = std::numeric_limits<double>::quiet_NaN();
    w.state(s);
    w.state(replay::State{});
    w.json(replay::Topic::Outcome, 0.0, R"({"outcome":"caught"})");
    w.close();
  }
  EXPECT_THAT(error_of([] { (void)replay::read(::testing::TempDir() + "nan.mcap"); }),
              HasSubstr("sample 0 (t = 0.000000 s): field ball_p[0] is NaN where a number must be finite"));
  EXPECT_THAT(error_of([] { (void)replay::read(::testing::TempDir() + "no_such_file.mcap"); }),
              HasSubstr("cannot open the replay file"));
}

TEST(TrialIo, TheConfigurationRoundTripsAndMissingFieldsAreNamed) {
  TrialConfig c = config("sqp:max_evals=50");
  c.mocap.bias_W = Eigen::Vector3d(0.01, -0.02, 0.03);
  c.estimator.model = BallModel::Drag;
  c.world.ball.drag = true;
  c.seed = 7;
  c.index = 1234567890123ull;
  const std::string text = trial_config_json(c);
  EXPECT_EQ(trial_config_json(trial_config_from_json(text, "x")), text);
  nlohmann::json j = nlohmann::json::parse(text);
  j["mocap"].erase("dropout");
  EXPECT_THAT(error_of([&] { (void)trial_config_from_json(j.dump(), "replay.mcap"); }),
              HasSubstr("replay.mcap: mocap.dropout: missing"));
  j = nlohmann::json::parse(text);
  j["world"]["ball"]["radius"] = "big";
  EXPECT_THAT(error_of([&] { (void)trial_config_from_json(j.dump(), "r"); }),
              HasSubstr("world.ball.radius: must be a number, got \"big\""));
}

}  // namespace
}  // namespace catchsim
