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
// Besides libraries, in-process factories may be registered at run time (register_factory), e.g.
// a flight model written in Python by the bindings; they are listed and created like the others.
//
// Thread-safety: loading, registering and instantiating lock the registry, so several threads may
// create plugins at once (a factory is called without the lock held); errors() must not be read
// while another thread loads libraries.
#include <functional>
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

  /// Registers an in-process plugin of interface T under `alias` ("<kind>/<name>", the kind
  /// matching T, e.g. "flight/py_drag"): create<T>(alias) then returns factory()'s new instance.
  /// `origin` is what plugins() reports as its library and class ("python:mymodule.MyDrag").
  /// With `replace`, an alias an earlier register_factory call took is replaced (a library's alias
  /// never is). Throws throwkit::Error naming the alias when it has no "<kind>/" prefix of T's
  /// kind, is taken, or the factory is empty. A factory must be callable from any thread.
  template <class T>
  void register_factory(const std::string& alias, std::function<std::shared_ptr<T>()> factory,
                        const std::string& origin, bool replace = false) {
    if (!factory) throw_empty_factory(alias);
    register_raw(alias, interface_name<T>(),
                 [f = std::move(factory)]() -> std::shared_ptr<Plugin> { return f(); }, origin, replace);
  }
  /// Removes an alias added by register_factory; false when there is none (library aliases stay).
  bool unregister_factory(const std::string& alias);

 private:
  using RawFactory = std::function<std::shared_ptr<Plugin>()>;
  void register_raw(const std::string& alias, const std::string& iface, RawFactory factory,
                    const std::string& origin, bool replace);
  [[noreturn]] static void throw_empty_factory(const std::string& alias);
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
