#include "catchsim/planners/plugin.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>

namespace catchsim {
namespace {

/// A plug-in's planner as the trial runs it: what it throws, and a success no catch can be, become
/// a PluginError naming the plug-in.
class GuardedPlanner final : public Planner {
 public:
  GuardedPlanner(std::unique_ptr<Planner> planner, std::string origin)
      : planner_(std::move(planner)), origin_(std::move(origin)) {}
  std::string name() const override { return planner_->name(); }

 protected:
  PlanResult solve(const CatchProblem& problem) override {
    PlanResult r;
    try {
      r = planner_->plan(problem);
    } catch (const std::exception& e) {
      throw PluginError(origin_ + ": planner " + name() + ": " + e.what());
    }
    const std::string problem_with = plan_result_problem(r);
    if (!problem_with.empty()) throw PluginError(origin_ + ": planner " + name() + ": " + problem_with);
    return r;
  }

 private:
  std::unique_ptr<Planner> planner_;
  std::string origin_;
};

/// A plug-in's controller likewise: commands must be finite.
class GuardedController final : public Controller {
 public:
  GuardedController(std::unique_ptr<Controller> controller, std::string origin)
      : controller_(std::move(controller)), origin_(std::move(origin)) {}
  std::string name() const override { return controller_->name(); }
  JointVector command(const ControlInput& in) override {
    JointVector cmd;
    try {
      cmd = controller_->command(in);
    } catch (const std::exception& e) {
      throw PluginError(origin_ + ": controller " + name() + ": " + e.what());
    }
    if (!cmd.allFinite())
      throw PluginError(origin_ + ": controller " + name() + ": a non-finite command at t = " + format_value(in.t) + " s");
    return cmd;
  }

 private:
  std::unique_ptr<Controller> controller_;
  std::string origin_;
};

/// The loading program's registry, each kind marked with the plug-in it came from and guarded.
class Host final : public PluginHost {
 public:
  explicit Host(std::string origin) : origin_(std::move(origin)) {}
  void add_planner(PlannerKind kind) override {
    kind.info.origin = origin_;
    if (kind.make)
      kind.make = [make = std::move(kind.make), origin = origin_](const RobotModel& model, const ParamReader& read) {
        return std::unique_ptr<Planner>(std::make_unique<GuardedPlanner>(make(model, read), origin));
      };
    register_planner(std::move(kind));
  }
  void add_controller(ControllerKind kind) override {
    kind.info.origin = origin_;
    if (kind.make)
      kind.make = [make = std::move(kind.make), origin = origin_](const ControllerSetting& s, const ParamReader& read) {
        return std::unique_ptr<Controller>(std::make_unique<GuardedController>(make(s, read), origin));
      };
    register_controller(std::move(kind));
  }

 private:
  std::string origin_;
};

std::mutex& plugins_mutex() {
  static std::mutex m;
  return m;
}

std::vector<std::string>& plugins() {
  static std::vector<std::string> loaded;
  return loaded;
}

}  // namespace

void load_plugin(const std::string& given) {
  std::error_code ec;
  const std::filesystem::path file = std::filesystem::weakly_canonical(std::filesystem::absolute(given, ec), ec);
  const std::string path = ec ? given : file.string();
  std::lock_guard<std::mutex> lock(plugins_mutex());
  for (const std::string& p : plugins())
    if (p == path) return;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(given + ": plug-in: no such file (--plugin takes a shared library built with CATCHSIM_PLUGIN)");
  // RTLD_LOCAL: the plug-in's copy of catchsim stays its own; its kinds reach ours through Host.
  void* library = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr) {
    const char* why = dlerror();
    throw InputError(given + ": plug-in: cannot load it: " + (why != nullptr ? why : "unknown error"));
  }
  using Entry = const PluginInfo* (*)();
  const auto entry = reinterpret_cast<Entry>(dlsym(library, CATCHSIM_PLUGIN_ENTRY));
  if (entry == nullptr) {
    dlclose(library);
    throw InputError(given + ": plug-in: no " CATCHSIM_PLUGIN_ENTRY " entry point: not a catchsim plug-in of this "
                     "interface (its source must end with CATCHSIM_PLUGIN(...), built against catchsim " +
                     std::string(kVersion) + ")");
  }
  const PluginInfo* info = entry();
  std::string mismatch;
  if (info == nullptr || info->add_kinds == nullptr)
    mismatch = "its entry point returned nothing to register";
  else if (info->abi != kPluginAbi)
    mismatch = "built for plug-in ABI " + std::to_string(info->abi) + ", this catchsim has ABI " + std::to_string(kPluginAbi);
  else if (info->catchsim_version == nullptr || std::string(info->catchsim_version) != kVersion)
    mismatch = std::string("built against catchsim ") + (info->catchsim_version ? info->catchsim_version : "?") +
               ", this is catchsim " + kVersion;
  else if (info->compiler == nullptr || std::string(info->compiler) != CATCHSIM_PLUGIN_COMPILER)
    mismatch = std::string("built with ") + (info->compiler ? info->compiler : "?") + ", this catchsim with " +
               CATCHSIM_PLUGIN_COMPILER;
  if (!mismatch.empty()) {
    dlclose(library);
    throw InputError(given + ": plug-in: " + mismatch + " (rebuild it against this catchsim)");
  }
  Host host(path);
  try {
    info->add_kinds(host);
  } catch (const InputError& e) {
    throw InputError(given + ": plug-in: " + e.what());
  } catch (const std::exception& e) {
    throw InputError(given + ": plug-in: it threw while registering its kinds: " + e.what());
  }
  // Never closed: the kinds it registered run its code.
  plugins().push_back(path);
}

std::vector<std::string> loaded_plugins() {
  std::lock_guard<std::mutex> lock(plugins_mutex());
  return plugins();
}

}  // namespace catchsim
