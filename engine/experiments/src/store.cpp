#include "catchsim/experiments/store.hpp"

#include "catchsim/recordings/recording_ros2.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <tuple>

namespace catchsim {
namespace {

namespace fs = std::filesystem;

constexpr const char* kScenarioFormat = "catchsim-scenario-1";

/// The file's path with links resolved, so that it names the file wherever the program ran from.
std::string absolute(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(path, ec);
  return (ec ? fs::path(path) : p).lexically_normal().string();
}

/// A results line longer than this is no trial record (one is under 1 KiB).
constexpr std::size_t kMaxRecordLine = 64u << 10;
/// A campaign directory holds at most 4,194,304 trials (check_campaign_size), each under 1 KiB.
constexpr std::uint64_t kMaxResultsBytes = 4ull << 30;

/// A recording larger than this is refused before it is read: an hour at 250 Hz is 32 MB.
constexpr std::uint64_t kMaxRecordingBytes = 1ull << 30;

InputFile input_file(const std::string& path, const std::string& what, std::uint64_t max_bytes = 64ull << 20) {
  return {absolute(path), content_hash(fields::read_file(path, what, max_bytes))};
}

std::string manifest_text(const Scenario& s) { return fields::to_json(s, 2) + "\n"; }

}  // namespace

void InputFile::fields(fields::Archive& a) {
  a.text("path", path);
  a.text("hash", hash, fields::Need::Optional);
}

void InputFiles::fields(fields::Archive& a) {
  a.object("robot", robot);
  a.object("urdf", urdf);
  a.object("links", links);
  a.object("ball", ball);
  // Optional: manifests from before cups were described and the pair table have neither.
  a.object("cup", cup, fields::Need::Optional);
  a.object("pairs", pairs, fields::Need::Optional);
  a.object("distribution", distribution);
}

std::string content_hash(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

InputFiles hash_inputs(const std::string& robot, const std::string& urdf, const std::string& links,
                       const std::string& ball, const std::string& cup, const std::string& pairs,
                       const std::string& distribution, const RobotDescription& description) {
  InputFiles in;
  in.robot = input_file(robot, "robot description");
  std::string urdf_and_meshes = fields::read_file(urdf, "URDF");
  for (const LinkDescription& link : description.links)
    for (const std::vector<Shape>* shapes : {&link.visuals, &link.collisions})
      for (const Shape& s : *shapes)
        if (s.type == ShapeType::Mesh && !s.mesh_path.empty()) urdf_and_meshes += fields::read_file(s.mesh_path, "mesh");
  in.urdf = {absolute(urdf), content_hash(urdf_and_meshes)};
  in.links = input_file(links, "links description");
  in.ball = input_file(ball, "ball description");
  in.cup = input_file(cup, "cup description");
  in.pairs = input_file(pairs, "contact pair table");
  in.distribution = input_file(distribution, "throw distribution");
  return in;
}

void check_inputs_unchanged(const InputFiles& recorded, const InputFiles& now, const std::string& where) {
  const std::pair<const char*, std::pair<const InputFile*, const InputFile*>> files[] = {
      {"robot", {&recorded.robot, &now.robot}},
      {"urdf", {&recorded.urdf, &now.urdf}},
      {"links", {&recorded.links, &now.links}},
      {"ball", {&recorded.ball, &now.ball}},
      {"cup", {&recorded.cup, &now.cup}},
      {"pairs", {&recorded.pairs, &now.pairs}},
      {"distribution", {&recorded.distribution, &now.distribution}}};
  for (const auto& [name, pair] : files) {
    const auto& [was, is] = pair;
    if (!was->hash.empty() && was->hash != is->hash)
      throw InputError(where + ": inputs." + name + ": " + is->path + " no longer holds what it held (hash " + was->hash +
                       ", now " + is->hash + ")");
  }
}

void CampaignSettings::fields(fields::Archive& a) {
  a.text("distribution", distribution);
  a.integer("throws", throws, 1, 100000000);
  a.texts("planners", planners);
  a.unsigned64("seed", seed);
  a.integer("shard_index", shard_index, 0, 999999);
  a.integer("shard_count", shard_count, 1, 1000000);
}

void RecordedSource::fields(fields::Archive& a) {
  a.objects("files", files, 1, 100000);
  a.number("unit", frame.unit, fields::closed(1e-6, 1e6));
  a.boolean("y_up", frame.y_up);
  a.vector3("offset", frame.offset, fields::closed(-1e4, 1e4));
  a.number("yaw_deg", frame.yaw_deg, fields::closed(-360.0, 360.0));
  a.text("frame", frame.frame);
  a.number("max_gap", frame.max_gap, fields::closed(1e-6, 3600.0));
  a.number("noise_sigma", segment.noise_sigma, fields::closed(1e-6, 1.0));
  a.number("window", segment.window, fields::closed(1e-3, 10.0));
  a.number("min_speed", segment.min_speed, fields::closed(0.0, 100.0));
  a.number("min_duration", segment.min_duration, fields::closed(0.0, 100.0));
  a.number("segment_max_gap", segment.max_gap, fields::closed(1e-6, 3600.0));
  a.number("floor_z", segment.floor_z, fields::closed(-1e4, 1e4));
  a.number("max_drag", segment.max_drag, fields::closed(0.0, 100.0));
  a.text("topic", topic);
  a.text("child_frame", child_frame);
  a.boolean("log_time", log_time);
}

void resolve_recordings(const std::vector<std::string>& given, RecordedSource& source) {
  source.files.clear();
  for (const std::string& g : given) {
    std::error_code ec;
    if (fs::is_directory(g, ec)) {
      std::vector<std::string> found;
      for (const fs::directory_entry& e : fs::directory_iterator(g, ec)) {
        const std::string ext = e.path().extension().string();
        if (e.is_regular_file(ec) && (ext == ".csv" || ext == ".mcap")) found.push_back(e.path().string());
      }
      if (ec) throw InputError(g + ": cannot list the directory: " + ec.message());
      if (found.empty()) throw InputError(g + ": the directory holds no recording (.csv or .mcap)");
      std::sort(found.begin(), found.end());
      for (const std::string& f : found) source.files.push_back(input_file(f, "recording", kMaxRecordingBytes));
    } else {
      source.files.push_back(input_file(g, "recording", kMaxRecordingBytes));
    }
  }
  if (source.files.empty()) throw InputError("--recorded: no recording given");
}

void make_scratch_dir(const std::string& dir, const std::string& command) {
  const fs::path marker = fs::path(dir) / ".catchsim-scratch";
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw InputError(shown_path(dir) + ": not a directory (" + command + " --dir)");
    const bool ours = fs::is_regular_file(fs::symlink_status(marker, ec));
    if (!ours && !fs::is_empty(dir, ec))
      throw InputError(shown_path(dir) + ": holds files " + command + " did not make (there is no " +
                       marker.filename().string() + " in it), and " + command +
                       " clears its --dir before it writes: give a new or empty directory");
    // The entries, not the directory: it may be a link to a scratch disk.
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) fs::remove_all(it->path(), ec);
    if (ec) throw InputError(shown_path(dir) + ": cannot clear: " + ec.message());
  }
  fs::create_directories(dir, ec);
  if (ec) throw_file_error(shown_path(dir) + ": cannot create", ec.value());
  fields::write_file(marker.string(), "made by catchsim " + command + ", which clears and remakes this directory\n");
}

Recording read_source_recording(const std::string& path, const RecordedSource& source) {
  return read_recording(path, source.frame, Ros2Options{source.topic, source.child_frame, source.log_time});
}

std::vector<RecordedFlight> load_recorded_flights(const RecordedSource& source, std::ostream* report) {
  std::vector<RecordedFlight> out;
  for (const InputFile& f : source.files) {
    // A scenario (a manifest) names its recordings with the hashes catchsim wrote, and a file is
    // parsed only when it holds those bytes: a path in a shared manifest can make catchsim read no
    // other file, nor show any of its content in a message.
    if (f.hash.empty())
      throw InputError(shown_path(f.path) + ": recorded.files: no hash; a scenario names each recording with the hash "
                       "its campaign wrote (give a new recording with --recorded)");
    const std::string bytes = fields::read_file(f.path, "recording", kMaxRecordingBytes);
    const std::string hash = content_hash(bytes);
    if (hash != f.hash)
      throw InputError(f.path + ": the recording changed: it hashes to " + hash + ", the campaign recorded " + f.hash);
    const Recording r = read_source_recording(f.path, source);
    const Segmentation seg = segment_throws(r, source.segment);
    if (report != nullptr)
      for (const SkippedStretch& s : seg.skipped)
        *report << f.path << ": skipped " << format_value(s.t0) << " to " << format_value(s.t1) << " s: " << s.why << "\n";
    if (seg.throws.empty()) throw InputError(f.path + ": no throw found in the recording");
    for (const RecordedThrow& t : seg.throws) out.push_back(recorded_flight(r, t, hash));
  }
  return out;
}

void Scenario::fields(fields::Archive& a) {
  std::string format = kScenarioFormat;
  a.text("format", format, fields::Need::Optional, {kScenarioFormat});
  a.text("profile", profile, fields::Need::Optional);
  a.object("inputs", inputs);
  a.nested("trial", [&](fields::Archive& t) { trial.shared_fields(t); });
  a.nested("campaign", [&](fields::Archive& c) { campaign.fields(c); }, fields::Need::Required,
           a.reading() ? &has_campaign : nullptr);
  bool has_recorded = !recorded.files.empty();
  a.nested("recorded", [&](fields::Archive& r) { recorded.fields(r); }, fields::Need::Optional, &has_recorded);
  bool has_throws_file = !throws_file.path.empty();
  a.nested("throws_file", [&](fields::Archive& f) { throws_file.fields(f); }, fields::Need::Optional, &has_throws_file);
  bool has_plugins = !plugins.empty();
  a.nested("plugins", [&](fields::Archive& p) { p.objects("files", plugins, 1, 100); }, fields::Need::Optional,
           &has_plugins);
}

std::vector<ResolvedThrow> load_listed_throws(Scenario& s, const Eigen::Vector3d& target) {
  if (s.throws_file.path.empty()) return {};
  const std::string text = fields::read_file(s.throws_file.path, "throws file", 1ull << 30);
  const std::string hash = content_hash(text);
  if (!s.throws_file.hash.empty() && s.throws_file.hash != hash)
    throw InputError(s.throws_file.path + ": the throws file changed since the campaign was run (throws_file.hash " +
                     s.throws_file.hash + " there, " + hash + " now)");
  s.throws_file.hash = hash;
  return read_throws_csv(s.throws_file.path, target);
}

void read_scenario(const std::string& path, Scenario& s) {
  fields::from_json(fields::read_file(path, "scenario", 1u << 20), path, s, fields::Mode::Overrides);
}

std::optional<fields::Difference> campaign_difference(const Scenario& a, const Scenario& b, bool across_shards) {
  auto comparable = [&](const Scenario& s) {
    fields::Flat out;
    for (auto& [path, value] : fields::flatten(fields::of(s))) {
      const bool is_path = path.size() > 5 && path.compare(path.size() - 5, 5, ".path") == 0;
      const bool shard = path == "campaign.shard_index" || path == "campaign.shard_count";
      if (is_path || path == "profile" || path == "campaign.throws" || path == "campaign.distribution" || (across_shards && shard)) continue;
      out.emplace_back(path, value);
    }
    return out;
  };
  return fields::first_difference(comparable(a), comparable(b));
}

std::vector<std::string> settings_changed(const Scenario& defaults, const Scenario& s) {
  auto settings = [](const Scenario& x) {
    fields::Flat out;
    for (const auto& entry : fields::flatten(fields::of(x))) {
      const std::string& path = entry.first;
      if (path.rfind("trial.", 0) == 0 || path.rfind("campaign.", 0) == 0) out.push_back(entry);
    }
    return out;
  };
  std::vector<std::string> out;
  const fields::Flat a = settings(defaults), b = settings(s);
  // An element the defaults' list has not (a camera added) is one setting, named by its name.
  std::string element;
  for (const fields::Difference& d : fields::differences(a, b)) {
    const std::size_t close = d.path.find("].");
    if (d.a == "(absent)" && close != std::string::npos) {
      if (d.path.compare(0, close + 1, element) == 0) continue;
      element = d.path.substr(0, close + 1);
      std::string name;
      for (const auto& [path, value] : b)
        if (path == element + ".name") name = value;
      out.push_back(element + " = " + (name.empty() ? "added (its fields in manifest.json)" : name + " (added; its fields in manifest.json)"));
      continue;
    }
    out.push_back(d.path + " = " + (d.b.empty() ? "(none)" : d.b));
  }
  return out;
}

void TrialRecord::fields(fields::Archive& a) {
  a.integer("index", index, 0, 100000000);
  a.text("planner", planner);
  a.nested("throw", [&](fields::Archive& t) {
    release.fields(t);
    t.number("flight_time", flight_time, fields::non_negative());
  });
  bool has_recording = !recording.empty();
  a.nested("recorded", [&](fields::Archive& r) {
    r.text("file", recording);
    r.integer("throw_id", throw_id, -(1LL << 62), 1LL << 62);
  }, fields::Need::Optional, &has_recording);
  // Optional for the records written before it: absent, it stays unknown, and is written as absent.
  std::string cause_name = cause ? to_string(*cause) : "";
  std::vector<std::string> causes;
  for (const auto& [name, c] : kCauseNames) causes.emplace_back(name);
  if (a.reading() || cause) a.text("cause", cause_name, fields::Need::Optional, causes);
  if (a.reading()) {
    cause.reset();
    for (const auto& [name, c] : kCauseNames)
      if (cause_name == name) cause = c;
  }
  result.fields(a);
  a.number_list("plan_ms", plan_ms, fields::non_negative(), fields::Need::Optional);
}

std::vector<TrialRecord> read_results(const std::string& path) {
  std::vector<TrialRecord> out;
  std::error_code ec;
  if (!fs::exists(path, ec)) return out;
  const std::uint64_t size = fields::regular_file_size(path, "results file");
  if (size > kMaxResultsBytes)
    throw InputError(path + ": results file of " + std::to_string(size) + " bytes exceeds the limit of " +
                     std::to_string(kMaxResultsBytes) + " (a campaign's trials, each under 1 KiB)");
  // Line by line, each bounded: a file's size says nothing of its longest line.
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(shown_path(path) + ": cannot open results file");
  std::vector<char> buf(kMaxRecordLine + 1);
  for (int line_no = 1; in.peek() != std::ifstream::traits_type::eof(); ++line_no) {
    in.getline(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (in.fail() && !in.eof())
      throw InputError(path + ":" + std::to_string(line_no) + ": a line over " + std::to_string(kMaxRecordLine) +
                       " bytes, which no trial record is");
    const bool complete = !in.eof();  // its newline was read
    const std::string line(buf.data(), static_cast<std::size_t>(in.gcount()) - (complete ? 1 : 0));
    if (line.empty()) continue;
    TrialRecord r;
    try {
      fields::from_json(line, path + ":" + std::to_string(line_no), r);
    } catch (const InputError&) {
      if (!complete) break;  // a line cut short by a kill: the last one, without its newline
      throw;
    }
    out.push_back(r);
  }
  return out;
}

Scenario read_manifest(const std::string& dir) {
  if (dir.empty()) throw InputError("campaign directory: the path is empty");
  const std::string path = (fs::path(dir) / "manifest.json").string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": missing (not a campaign directory?)");
  Scenario s;
  fields::from_json(fields::read_file(path, "campaign manifest", 1u << 20), path, s);
  return s;
}

CampaignStore::CampaignStore(const std::string& dir, const Scenario& manifest, bool resume) : dir_(dir) {
  const fs::path d = dir, results = d / "results.jsonl", manifest_path = d / "manifest.json";
  // Rendered before the directory is made, so that a manifest JSON cannot hold (text that is not
  // UTF-8) is refused with nothing left behind.
  const std::string manifest_json = manifest_text(manifest);
  std::error_code ec;
  fs::create_directories(d, ec);
  if (ec) throw_file_error(dir + ": cannot create the output directory", ec.value());
  // One campaign per directory: two appending to one results.jsonl would run trials twice. An
  // flock, so a killed campaign leaves no stale lock behind.
  const std::string lock = (d / ".lock").string();
  lock_fd_ = ::open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw_file_error(lock + ": cannot create the campaign lock", errno);
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    throw InputError(dir + ": another catchsim campaign is running in this directory");
  }
  try {
    if (fs::exists(results, ec)) {
      if (!resume)
        throw InputError(results.string() + " exists: pass --resume to continue that campaign, or another --out");
      const Scenario old = read_manifest(dir);
      if (const auto diff = campaign_difference(old, manifest, false))
        throw InputError(manifest_path.string() + ": cannot resume: the campaign there has " + diff->path + " = " + diff->a +
                         ", this run " + diff->b + " (pass --config " + manifest_path.string() +
                         " to continue it as it was)");
      if (manifest.campaign.throws < old.campaign.throws)
        throw InputError(manifest_path.string() + ": cannot resume: the campaign there has " +
                         std::to_string(old.campaign.throws) + " throws; --throws " +
                         std::to_string(manifest.campaign.throws) + " would leave some out (give at least that many)");
      // Drop a line cut short by a kill, so that appending starts on a line boundary: the end of
      // the file back to its last newline, which is within one record's length of it.
      const std::uint64_t size = fields::regular_file_size(results.string(), "results file");
      const std::uint64_t tail_size = std::min<std::uint64_t>(size, kMaxRecordLine + 1);
      std::string tail(static_cast<std::size_t>(tail_size), '\0');
      std::ifstream in(results, std::ios::binary);
      in.seekg(static_cast<std::streamoff>(size - tail_size));
      if (!in.read(tail.data(), static_cast<std::streamsize>(tail_size)))
        throw InputError(results.string() + ": cannot read results file");
      const auto last_newline = tail.find_last_of('\n');
      if (last_newline == std::string::npos && size > tail_size)
        throw InputError(results.string() + ": its last line is over " + std::to_string(kMaxRecordLine) +
                         " bytes, which no trial record is");
      const std::uint64_t keep = last_newline == std::string::npos ? 0 : size - tail_size + last_newline + 1;
      if (keep != size) fs::resize_file(results, keep);
      for (const TrialRecord& r : read_results(results.string())) done_.insert({r.index, r.planner});
      if (manifest.campaign.throws > old.campaign.throws) fields::write_file(manifest_path, manifest_json);
    } else {
      fields::write_file(manifest_path, manifest_json);
    }
    // Appended to only as a regular file: through a symlink to /dev/zero every trial would be
    // written away with nothing to show for it.
    const int fd = ::open(results.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC | O_NONBLOCK, 0644);
    if (fd < 0) throw InputError(results.string() + ": cannot open for writing: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      throw InputError(results.string() + ": not a regular file (a directory, a device or a FIFO); catchsim "
                       "appends only to files");
    }
    results_ = ::fdopen(fd, "ab");
    if (results_ == nullptr) {
      ::close(fd);
      throw InputError(results.string() + ": cannot open for writing");
    }
  } catch (...) {
    ::close(lock_fd_);
    throw;
  }
}

CampaignStore::~CampaignStore() {
  if (results_ != nullptr) std::fclose(results_);
  ::close(lock_fd_);
}

bool CampaignStore::append(const TrialRecord& record) {
  const std::string line = fields::to_json(record) + "\n";
  return std::fwrite(line.data(), 1, line.size(), results_) == line.size() && std::fflush(results_) == 0;
}

std::string CampaignStore::results_path() const { return (fs::path(dir_) / "results.jsonl").string(); }

void write_campaign(const std::string& dir, const Scenario& manifest, std::vector<TrialRecord> records) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw_file_error(dir + ": cannot create the output directory", ec.value());
  const fs::path results = fs::path(dir) / "results.jsonl";
  if (fs::exists(results, ec)) throw InputError(results.string() + " exists: write into a new directory");
  std::sort(records.begin(), records.end(), [](const TrialRecord& a, const TrialRecord& b) {
    return std::tie(a.index, a.planner) < std::tie(b.index, b.planner);
  });
  std::string text;
  for (const TrialRecord& r : records) text += fields::to_json(r) + "\n";
  fields::write_file(fs::path(dir) / "manifest.json", manifest_text(manifest));
  fields::write_file(results, text);
}

}  // namespace catchsim
