#pragma once
// Plugin registry on ignition-plugin. Loads every shared library found on THROWKIT_PLUGIN_PATH
// (colon-separated folders or .so files), then in the plugin folder shipped with the running
// libthrowkit (install_paths.hpp: <libdir>/throwkit/plugins, or the build tree's), then in a
// config's plugin_paths (make_setup); a library file name already loaded is skipped (the first
// folder wins). It refuses
// libraries built against another throwkit plugin API version, and instantiates plugins by alias
// ("flight/gravity"). Kinds are the alias prefixes: flight, feasibility, trajectory, effector, sim;
// each kind is one interface. Code that needs "a plugin that can do X" asks for the interface
// (create_first) and reads the instance's capabilities(), never the alias text.
//
// Thread-safety: loading and instantiating lock the registry, so several threads may create
// plugins at once; errors() must not be read while another thread loads libraries.
#include <memory>
#include <string>
#include <vector>

#include "throwkit/plugin.hpp"

namespace throwkit {

class FlightModel;
class FeasibilityChecker;
class TrajectoryGenerator;
class EndEffector;
class Simulator;

struct PluginInfo {
  std::string alias, kind, library, class_name;
  std::vector<std::string> interfaces;
};

class PluginRegistry {
 public:
  /// Process-wide registry, loading the default search path on first use.
  static PluginRegistry& instance();
  PluginRegistry();
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  /// Loads one library. Throws throwkit::Error if it cannot be opened, has no throwkit API
  /// version symbol, was built for another API version, or registers no throwkit plugin.
  void load_library(const std::string& path);
  /// Loads every lib*.so in a folder; a failing library is recorded in errors(), not thrown.
  void load_folder(const std::string& folder);
  /// Default search path: $THROWKIT_PLUGIN_PATH, then the running library's own plugin folder
  /// (install_location().plugin_dir).
  static std::vector<std::string> default_search_path();

  std::vector<PluginInfo> plugins() const;
  std::vector<std::string> aliases(const std::string& kind) const;
  const std::vector<std::string>& errors() const;

  /// Instantiates `alias` as interface T (FlightModel, ...). Unknown alias: an error listing the
  /// available aliases of that kind. The returned pointer keeps its library loaded.
  template <class T>
  std::shared_ptr<T> create(const std::string& alias) const {
    auto p = std::static_pointer_cast<T>(create_raw(alias, interface_name<T>()));
    p->set_alias(alias);
    return p;
  }

  /// Instantiates the first loaded plugin implementing interface T (in alias order), e.g. the
  /// simulator to use when a config names none. No such plugin: an error naming the interface
  /// and listing every loaded plugin.
  template <class T>
  std::shared_ptr<T> create_first() const {
    return create<T>(first_implementing(interface_name<T>()));
  }

  template <class T>
  static const char* interface_name();

 private:
  std::shared_ptr<Plugin> create_raw(const std::string& alias, const std::string& iface) const;
  std::string first_implementing(const std::string& iface) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

template <> const char* PluginRegistry::interface_name<FlightModel>();
template <> const char* PluginRegistry::interface_name<FeasibilityChecker>();
template <> const char* PluginRegistry::interface_name<TrajectoryGenerator>();
template <> const char* PluginRegistry::interface_name<EndEffector>();
template <> const char* PluginRegistry::interface_name<Simulator>();

/// Creates and configures a plugin in one step (params may be an empty/null node).
template <class T>
std::shared_ptr<T> make_plugin(const std::string& alias, const PluginContext& ctx,
                               const YamlReader& params) {
  auto p = PluginRegistry::instance().create<T>(alias);
  p->configure(ctx, params);
  return p;
}

}  // namespace throwkit
