#pragma once
/// Plug-ins: a shared library built against the installed package that registers planners and
/// controllers (registry.hpp) when catchsim loads it (`--plugin LIB.so`, Python's
/// catchsim.load_plugin). A plug-in defines one function and names it with CATCHSIM_PLUGIN:
///
///   #include <catchsim/planners/plugin.hpp>
///   void add_kinds(catchsim::PluginHost& host) {
///     host.add_planner(catchsim::planner_kind<MyParams, MyPlanner>("mine", "my planner"));
///   }
///   CATCHSIM_PLUGIN(add_kinds)
///
/// and is built as a MODULE library linking catchsim::planners. Its kinds then work wherever the
/// built-in ones do, under the determinism rules of registry.hpp. The loader checks the plug-in's
/// ABI version, catchsim version and compiler against its own and refuses a mismatch by name: the
/// kinds cross the library boundary as C++ objects, so both sides must agree on their layout.

#include "catchsim/core/version.hpp"
#include "catchsim/planners/registry.hpp"

#include <string>
#include <vector>

namespace catchsim {

/// The plug-in interface's version: raised whenever what crosses the boundary changes
/// (PluginInfo, PluginHost, the kinds, Planner, Controller and the types they take).
inline constexpr int kPluginAbi = 1;

/// What a plug-in registers its kinds with: the loading program's registry.
class PluginHost {
 public:
  virtual void add_planner(PlannerKind kind) = 0;
  virtual void add_controller(ControllerKind kind) = 0;

 protected:
  ~PluginHost() = default;
};

/// What CATCHSIM_PLUGIN's entry point returns.
struct PluginInfo {
  int abi;
  const char* catchsim_version;
  const char* compiler;  ///< the compiler and C++ library the plug-in was built with
  void (*add_kinds)(PluginHost& host);
};

/// The compiler and C++ library ABI of this translation unit, as PluginInfo::compiler holds it.
#define CATCHSIM_PLUGIN_COMPILER __VERSION__ " cxx11abi=" CATCHSIM_PLUGIN_STR(_GLIBCXX_USE_CXX11_ABI)
#define CATCHSIM_PLUGIN_STR(x) CATCHSIM_PLUGIN_STR2(x)
#define CATCHSIM_PLUGIN_STR2(x) #x

/// The entry point's name: the ABI version is part of it, so a plug-in of another interface is
/// refused before anything of it runs.
#define CATCHSIM_PLUGIN_ENTRY "catchsim_plugin_v1"

/// Defines the plug-in's entry point, which hands `add_kinds` to the loader.
#define CATCHSIM_PLUGIN(add_kinds)                                                                   \
  extern "C" __attribute__((visibility("default"))) const ::catchsim::PluginInfo* catchsim_plugin_v1() { \
    static const ::catchsim::PluginInfo info{::catchsim::kPluginAbi, CATCHSIM_VERSION_STRING,          \
                                             CATCHSIM_PLUGIN_COMPILER, &add_kinds};                 \
    return &info;                                                                                     \
  }

/// Loads the plug-in and registers its kinds (their origin its path), once per file: loading the
/// same file again does nothing. InputError naming the file when it is missing, is not a shared
/// library, has no entry point, was built for another ABI, catchsim version or compiler, or
/// registers a name already taken; a plug-in's own exception while registering is reported the same
/// way. A plug-in stays loaded for the life of the process.
void load_plugin(const std::string& path);
/// The files loaded, in order (absolute paths).
std::vector<std::string> loaded_plugins();

}  // namespace catchsim
