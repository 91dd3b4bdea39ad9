// The field-list vocabulary on its own: one list writes JSON, reads it strictly or as a patch,
// validates, and flattens for comparisons.
#include "catchsim/core/fields.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace catchsim {
namespace {

using ::testing::HasSubstr;

struct Inner {
  double gain = 2.0;
  Eigen::Vector3d offset = Eigen::Vector3d(0.0, -0.0, 1.5);
  void fields(fields::Archive& a) {
    a.number("gain", gain, fields::positive());
    a.vector3("offset", offset, fields::closed(-2.0, 2.0));
  }
};

enum class Mode2 { Fast, Slow };

struct Sample {
  std::string name = "a \"quoted\" \\ name";
  int count = 3;
  std::uint64_t seed = 18446744073709551615ull;
  bool on = true;
  Mode2 mode = Mode2::Slow;
  std::vector<std::string> tags = {"x", "y"};
  double angle = 0.5;  ///< rad; degrees in the file
  double tiny = -0.0;
  Inner inner;
  bool has_extra = false;
  Inner extra;
  std::vector<Inner> list = {Inner{}, Inner{1e-300, Eigen::Vector3d(1, 2, -2)}};
  std::string note;

  void fields(fields::Archive& a) {
    a.text("name", name);
    a.integer("count", count, 1, 10);
    a.unsigned64("seed", seed);
    a.boolean("on", on);
    a.enumeration("mode", mode, {{"fast", Mode2::Fast}, {"slow", Mode2::Slow}});
    a.texts("tags", tags);
    a.number("angle_deg", angle, fields::finite(), fields::Need::Required, 3.14159265358979323846 / 180.0);
    a.number("tiny", tiny);
    a.object("inner", inner);
    a.nested("extra", [&](fields::Archive& e) { extra.fields(e); }, fields::Need::Optional, &has_extra);
    a.objects("list", list, 1, 4);
    a.text("note", note, fields::Need::Optional);
  }
};

std::string error_of(const std::string& text, fields::Mode mode = fields::Mode::Strict) {
  Sample s;
  try {
    fields::from_json(text, "f.json", s, mode);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Fields, WhatIsWrittenReadsBackToTheSameBits) {
  Sample s;
  s.angle = 0.1;  // not a round number of degrees
  const std::string text = fields::to_json(s);
  Sample back;
  back.count = 7;
  back.list.clear();
  fields::from_json(text, "round trip", back);
  EXPECT_EQ(fields::to_json(back), text);
  EXPECT_EQ(back.name, s.name);
  EXPECT_EQ(back.seed, s.seed);
  EXPECT_EQ(back.mode, Mode2::Slow);
  EXPECT_TRUE(std::signbit(back.tiny)) << "negative zero survives: " << text;
  EXPECT_TRUE(std::signbit(back.inner.offset.y()));
  EXPECT_EQ(back.list.size(), 2u);
  EXPECT_EQ(back.list[1].gain, 1e-300);
  EXPECT_FALSE(back.has_extra) << "an absent optional object stays absent";
  EXPECT_THAT(text, HasSubstr("\"name\":\"a \\\"quoted\\\" \\\\ name\""));
  // Indented, objects take a line a key and number lists stay on one line.
  EXPECT_THAT(fields::to_json(s, 2), HasSubstr("\n  \"inner\": {\n    \"gain\": 2,\n    \"offset\": [0, -0.0, 1.5]\n  },"));
}

// JSON holds only UTF-8: text that is not is refused when written, naming the field and the byte,
// rather than written into a file that no reader (nor --resume) can open again.
TEST(Fields, TextThatIsNotUtf8IsRefusedWhenWrittenNotWrittenUnreadable) {
  Sample s;
  s.name = "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x8e\xbe";  // é, €, a 4-byte emoji
  const std::string text = fields::to_json(s);
  Sample back;
  fields::from_json(text, "utf-8", back);
  EXPECT_EQ(back.name, s.name);

  for (const char* bad : {"\x92.9", "a\xc3", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xff"}) {
    s.name = bad;
    try {
      (void)fields::to_json(s);
      ADD_FAILURE() << "wrote " << fields::printable_utf8(bad);
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("name: '")) << e.what();
      EXPECT_THAT(e.what(), HasSubstr("is not UTF-8 text (byte 0x")) << e.what();
      EXPECT_EQ(fields::invalid_utf8_at(e.what()), std::string_view::npos) << "the message itself is UTF-8";
    }
    // What the JSON reader refuses, the check refuses: the two agree on every case.
    EXPECT_FALSE(nlohmann::json::accept("\"" + std::string(bad) + "\""));
  }
  EXPECT_EQ(fields::invalid_utf8_at("ok \x92 here"), 3u);
  EXPECT_EQ(fields::printable_utf8("ok \x92 h\xc3\xa9"), "ok \\x92 h\xc3\xa9");
}

// The schema says what the strict reader accepts: types, ranges (in the file's unit), sizes,
// choices, and which keys are required.
TEST(Fields, TheJsonSchemaDescribesWhatTheStrictReaderAccepts) {
  Sample s;
  const nlohmann::json j = nlohmann::json::parse(fields::json_schema(fields::of(s), "test.Sample", "a sample"));
  EXPECT_EQ(j["title"], "test.Sample");
  EXPECT_EQ(j["type"], "object");
  EXPECT_FALSE(j["additionalProperties"].get<bool>());
  const nlohmann::json& p = j["properties"];
  EXPECT_EQ(p["count"], nlohmann::json::parse(R"({"type":"integer","minimum":1,"maximum":10})"));
  EXPECT_EQ(p["mode"]["enum"], nlohmann::json::parse(R"(["fast","slow"])"));
  EXPECT_EQ(p["tags"]["items"]["type"], "string");
  EXPECT_EQ(p["inner"]["properties"]["gain"]["exclusiveMinimum"], 0.0);
  EXPECT_EQ(p["inner"]["properties"]["offset"]["items"]["maximum"], 2.0);
  EXPECT_EQ(p["inner"]["properties"]["offset"]["minItems"], 3);
  EXPECT_EQ(p["list"]["items"]["properties"]["gain"]["type"], "number");
  EXPECT_EQ(p["list"]["minItems"], 1);
  EXPECT_EQ(p["list"]["maxItems"], 4);
  EXPECT_EQ(p["extra"]["type"], "object");
  std::vector<std::string> required = j["required"];
  EXPECT_THAT(required, ::testing::Contains("name"));
  EXPECT_THAT(required, ::testing::Not(::testing::Contains("extra")));
  EXPECT_THAT(required, ::testing::Not(::testing::Contains("note")));
  // Every key the reader knows is in the schema, and nothing else.
  EXPECT_EQ(p.size(), 12u);
}

TEST(Fields, StrictReadingNamesTheFileFieldAndValue) {
  const std::string ok = fields::to_json(Sample{});
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = ok;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  EXPECT_EQ(error_of(ok), "(accepted)");
  EXPECT_EQ(error_of(with("\"count\":3", "\"count\":11")), "f.json: count: must be an integer in [1, 10], got 11");
  EXPECT_EQ(error_of(with("\"count\":3", "\"count\":3.5")), "f.json: count: must be an integer in [1, 10], got 3.5");
  EXPECT_EQ(error_of(with("\"on\":true", "\"on\":1")), "f.json: on: must be true or false, got 1");
  EXPECT_EQ(error_of(with("\"mode\":\"slow\"", "\"mode\":\"medium\"")),
            "f.json: mode: must be \"fast\" or \"slow\", got \"medium\"");
  EXPECT_EQ(error_of(with("\"gain\":2,", "\"gain\":-1,")), "f.json: inner.gain: must be finite and > 0, got -1");
  EXPECT_EQ(error_of(with("[0,-0.0,1.5]", "[0,-0.0,3]")), "f.json: inner.offset[2]: must be in [-2, 2], got 3");
  EXPECT_EQ(error_of(with("[0,-0.0,1.5]", "[0,1]")), "f.json: inner.offset: must be an array of 3 numbers, got [0,1]");
  EXPECT_EQ(error_of(with("\"seed\":18446744073709551615", "\"seed\":-1")),
            "f.json: seed: must be a non-negative integer, got -1");
  EXPECT_EQ(error_of(with("\"tags\":[\"x\",\"y\"]", "\"tags\":[\"x\",2]")), "f.json: tags[1]: must be a string, got 2");
  // A misspelt key is named before the field it left missing.
  EXPECT_EQ(error_of(with("\"gain\":2,", "\"gian\":2,")), "f.json: inner.gian: unknown field");
  EXPECT_EQ(error_of(with("\"count\":3,", "")), "f.json: count: missing");
  EXPECT_EQ(error_of("{\"list\": []}", fields::Mode::Overrides),
            "f.json: list: must be a list of between 1 and 4 entries, got 0");
  EXPECT_THAT(error_of("{\"count\": 3"), HasSubstr("f.json: malformed JSON: "));
  EXPECT_THAT(error_of("[1, 2]"), HasSubstr("f.json: (top level): must be an object"));
  // JSON null is an absent optional field, and a wrong type for a required one.
  EXPECT_EQ(error_of(with("\"note\":\"\"", "\"note\":null")), "(accepted)");
  EXPECT_EQ(error_of(with("\"count\":3", "\"count\":null")), "f.json: count: must be an integer in [1, 10], got null");
}

// A hostile document is refused while it is parsed, and no message grows with it: 100,000
// levels once overflowed the stack of the message's printer, and a 1 MB value filled the message.
TEST(Fields, DeepDocumentsDuplicateKeysAndHugeValuesAreRefusedBriefly) {
  const std::string deep = "{\"count\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
  EXPECT_EQ(error_of(deep), "f.json: nested deeper than 64 levels");
  const std::string at_limit = "{\"count\": " + std::string(63, '[') + std::string(63, ']') + "}";
  EXPECT_EQ(error_of(at_limit),
            "f.json: count: must be an integer in [1, 10], got " + std::string(63, '[') + std::string(33, ']') + "...");
  EXPECT_EQ(error_of("{\"count\": " + std::string(64, '[') + std::string(64, ']') + "}"),
            "f.json: nested deeper than 64 levels");
  EXPECT_EQ(error_of("{\"count\": 3, \"count\": 4}"), "f.json: count: appears twice in one object");
  EXPECT_EQ(error_of("{\"inner\": {\"gain\": 1, \"gain\": 2}}", fields::Mode::Overrides),
            "f.json: inner.gain: appears twice in one object");
  // The same key in two objects is no duplicate.
  EXPECT_EQ(error_of("{\"inner\": {\"gain\": 1}, \"extra\": {\"gain\": 2}}", fields::Mode::Overrides), "(accepted)");
  const std::string huge(1 << 20, 'x');
  const std::string m = error_of("{\"count\": \"" + huge + "\"}");
  EXPECT_EQ(m, "f.json: count: must be an integer in [1, 10], got \"" + std::string(96, 'x') + "...\"");
  const std::string key = error_of("{\"" + huge + "\": 1}", fields::Mode::Overrides);
  EXPECT_EQ(key, "f.json: " + std::string(96, 'x') + ": unknown field");
  std::string wide = "{\"count\": [";
  for (int i = 0; i < 100000; ++i) wide += "1,";
  wide += "1]}";
  EXPECT_LT(error_of(wide).size(), 200u);
  // A cut never splits a UTF-8 sequence (the message stays valid UTF-8).
  const std::string accents = error_of("{\"count\": \"" + std::string(20, 'a') + [] {
    std::string e;
    for (int i = 0; i < 100; ++i) e += "\xC3\xA9";
    return e;
  }() + "\"}");
  EXPECT_EQ(fields::invalid_utf8_at(accents), std::string::npos) << accents;
}

TEST(Fields, AnOverridingReadChangesOnlyWhatTheFileNames) {
  Sample s;
  s.count = 5;
  fields::from_json("{\"inner\": {\"gain\": 4}, \"extra\": {\"gain\": 1}}", "patch.json", s, fields::Mode::Overrides);
  EXPECT_EQ(s.count, 5);
  EXPECT_EQ(s.inner.gain, 4.0);
  EXPECT_EQ(s.inner.offset.z(), 1.5);
  EXPECT_TRUE(s.has_extra);
  EXPECT_EQ(s.extra.gain, 1.0);
  EXPECT_EQ(error_of("{\"inner\": {\"gian\": 4}}", fields::Mode::Overrides), "f.json: inner.gian: unknown field");
}

struct WithPatch {
  std::string name;
  Inner config;
  void fields(fields::Archive& a) {
    a.text("name", name);
    a.patch("config", [&](fields::Archive& c) { config.fields(c); });
  }
};

TEST(Fields, APatchInsideAStrictFileIsPartialWhileTheRestIsRequired) {
  WithPatch w;
  fields::from_json("{\"name\": \"n\", \"config\": {\"gain\": 7}}", "w.json", w);
  EXPECT_EQ(w.config.gain, 7.0);
  EXPECT_EQ(w.config.offset.z(), 1.5);
  WithPatch missing;
  EXPECT_THROW(fields::from_json("{\"config\": {}}", "w.json", missing), InputError);
}

TEST(Fields, ValidationWalksTheSameRanges) {
  Sample s;
  EXPECT_NO_THROW(fields::validate(fields::of(s), "sample"));
  s.inner.gain = std::nan("");
  try {
    fields::validate(fields::of(s), "sample");
    ADD_FAILURE() << "NaN accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "sample: inner.gain: must be finite and > 0, got nan");
  }
  s = Sample{};
  s.list[1].offset.x() = 2.5;
  EXPECT_THROW(fields::validate(fields::of(s), "sample"), InputError);
  s = Sample{};
  s.list.clear();
  EXPECT_THROW(fields::validate(fields::of(s), "sample"), InputError);
}

TEST(Fields, FlatteningNamesEveryDifference) {
  Sample a, b;
  b.inner.offset.y() = 0.25;
  b.tags.push_back("z");
  b.has_extra = true;
  const auto diffs = fields::differences(fields::flatten(fields::of(a)), fields::flatten(fields::of(b)));
  ASSERT_EQ(diffs.size(), 6u);  // tags, inner.offset[1], and the four values of extra
  EXPECT_EQ(diffs[0].path, "tags");
  EXPECT_EQ(diffs[1].path, "inner.offset[1]");
  EXPECT_EQ(diffs[1].a, "-0");
  EXPECT_EQ(diffs[1].b, "0.25");
  EXPECT_EQ(diffs[2].path, "extra.gain");
  EXPECT_EQ(diffs[2].a, "(absent)");
  const auto first = fields::first_difference(fields::flatten(fields::of(a)), fields::flatten(fields::of(b)));
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->path, "tags");
  EXPECT_FALSE(fields::first_difference(fields::flatten(fields::of(a)), fields::flatten(fields::of(a))));
}

TEST(Fields, RangesDescribeThemselves) {
  EXPECT_EQ(fields::finite().describe(), "finite");
  EXPECT_EQ(fields::positive().describe(), "finite and > 0");
  EXPECT_EQ(fields::non_negative().describe(), "finite and >= 0");
  EXPECT_EQ(fields::closed(0, 1).describe(), "in [0, 1]");
  EXPECT_EQ(fields::above_up_to(0, 10).describe(), "in (0, 10]");
  EXPECT_FALSE(fields::finite().contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(fields::positive().contains(0.0));
  EXPECT_TRUE(fields::non_negative().contains(0.0));
}

TEST(Fields, AShellQuotedWordIsThatWordToTheShell) {
  // Each through /bin/sh itself: printf prints the one argument the shell made of the word.
  for (const std::string word : {"plain/path-1.json", "a b;$(touch PWNED)", "it's", "'", "", "ds:dx=0.05 `id`",
                                 "tab\there", "$HOME", "back\\slash", "new\nline"}) {
    const std::string command = "printf %s " + fields::shell_quoted(word);
    FILE* p = ::popen(command.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string got;
    char buf[256];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) got.append(buf, n);
    EXPECT_EQ(::pclose(p), 0) << command;
    EXPECT_EQ(got, word) << command;
  }
  EXPECT_EQ(fields::shell_quoted("campaign/manifest.json"), "campaign/manifest.json");
}

TEST(Fields, AnErrorsMessageIsBoundedAndShowsItsControlBytes) {
  const std::string nul("column 'y\0z' and \x1b[31m", 22);
  EXPECT_STREQ(InputError(nul).what(), "column 'y\\x00z' and \\x1B[31m");
  EXPECT_STREQ(InputError("two\n  lines\tand a tab").what(), "two\n  lines\tand a tab");
  const std::string huge = "f.csv: " + std::string(10u << 20, 'x');
  const std::string shown = InputError(huge).what();
  EXPECT_LT(shown.size(), kMaxMessageBytes + 64);
  EXPECT_THAT(shown, ::testing::EndsWith("... (" + std::to_string(huge.size() - kMaxMessageBytes) + " more bytes)"));
  // Cut before a character, never inside its UTF-8 sequence.
  const std::string euros = std::string(kMaxMessageBytes - 1, 'a') + "\xE2\x82\xAC\xE2\x82\xAC";
  const std::string cut = InputError(euros).what();
  EXPECT_EQ(cut.substr(0, kMaxMessageBytes - 1), std::string(kMaxMessageBytes - 1, 'a'));
  EXPECT_EQ(cut.substr(kMaxMessageBytes - 1), "... (6 more bytes)");
}

TEST(Fields, PathsFromDataFilesStayInTheirDirectory) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "confined";
  fs::create_directories(dir / "sub");
  std::error_code ec;
  fs::remove(dir / "out", ec);
  fs::create_directory_symlink("/etc", dir / "out");
  EXPECT_EQ(fields::confined_path(dir.string(), "sub/x.csv", "w"), fs::weakly_canonical(dir / "sub/x.csv").string());
  for (const std::string bad : {"../x.csv", "sub/../../x.csv", "/etc/shadow", "out/shadow", ""})
    EXPECT_THROW(fields::confined_path(dir.string(), bad, "cases[0]: recorded"), InputError) << bad;
  try {
    fields::confined_path(dir.string(), "out/shadow", "cases[0]: recorded");
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("cases[0]: recorded: \"out/shadow\" leads out of"));
  }
  for (const std::string good : {"ds_nominal_caught", "fig5", "a.b-c_1"}) EXPECT_NO_THROW(fields::require_plain_name(good, "n"));
  for (const std::string& bad : std::vector<std::string>{"../x", "a/b", ".hidden", "", "a b", std::string(101, 'a')})
    EXPECT_THROW(fields::require_plain_name(bad, "n"), InputError) << bad;
}

}  // namespace
}  // namespace catchsim
