#include "throwkit/registry.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <ignition/plugin/Loader.hh>
#include <map>
#include <mutex>
#include <set>
#include <utility>

#include "throwkit/end_effector.hpp"
#include "throwkit/error.hpp"
#include "throwkit/feasibility.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/install_paths.hpp"
#include "throwkit/simulator.hpp"
#include "throwkit/trajectory.hpp"

namespace throwkit {
namespace fs = std::filesystem;

template <> const char* PluginRegistry::interface_name<FlightModel>() { return "throwkit::FlightModel"; }
template <> const char* PluginRegistry::interface_name<FeasibilityChecker>() { return "throwkit::FeasibilityChecker"; }
template <> const char* PluginRegistry::interface_name<TrajectoryGenerator>() { return "throwkit::TrajectoryGenerator"; }
template <> const char* PluginRegistry::interface_name<EndEffector>() { return "throwkit::EndEffector"; }
template <> const char* PluginRegistry::interface_name<Simulator>() { return "throwkit::Simulator"; }

namespace {
const std::map<std::string, std::string> kKindInterface = {
    {"flight", "throwkit::FlightModel"},          {"feasibility", "throwkit::FeasibilityChecker"},
    {"trajectory", "throwkit::TrajectoryGenerator"}, {"effector", "throwkit::EndEffector"},
    {"sim", "throwkit::Simulator"}};

std::string kind_of(const std::string& alias) {
  auto slash = alias.find('/');
  return slash == std::string::npos ? std::string() : alias.substr(0, slash);
}

// Whether the library at `path` holds a plugin class already loaded from another file.
struct Duplicate {
  enum class Kind { none, same_file, other_file } kind = Kind::none;
  std::string class_name, message;
};

// A library whose plugin classes are already loaded from another file (a renamed copy) must not
// reach the registry's loader: ignition-plugin keeps the first library's class but swaps in the
// second library's handle, unloading the first while its factories are still in use (every
// command crashed). The classes are read with a throw-away loader of its own (the library stays
// loaded by the caller's handle). The same file under another name (a link) is only skipped.
Duplicate find_duplicate(const std::string& path, const std::vector<PluginInfo>& loaded) {
  ignition::plugin::Loader probe;
  for (const auto& name : probe.LoadLib(path))
    for (const PluginInfo& other : loaded) {
      if (other.class_name != name) continue;
      std::error_code ec;
      if (fs::equivalent(path, other.library, ec)) return {Duplicate::Kind::same_file, name, {}};
      std::string aliases;
      for (const auto& a : probe.AliasesOfPlugin(name))
        if (a != name) aliases += (aliases.empty() ? "" : ", ") + a;
      return {Duplicate::Kind::other_file, name,
              "plugin " + fs::absolute(path).lexically_normal().string() + ": its plugin class " + name +
                  (aliases.empty() ? "" : " (" + aliases + ")") + " is already loaded from " + other.library +
                  "; two copies of one plugin are ambiguous: remove one of them from THROWKIT_PLUGIN_PATH or "
                  "the plugin folders"};
    }
  return {};
}
}  // namespace

struct PluginRegistry::Impl {
  ignition::plugin::Loader loader;
  std::vector<PluginInfo> infos;
  std::map<std::string, size_t> by_alias;  // alias -> index in infos
  std::set<std::string> loaded_files;      // file names already loaded (first folder wins)
  std::map<std::string, std::string> conflicts;  // class name -> why it is ambiguous (two libraries)
  std::vector<std::string> errors;
  // alias -> in-process factory (register_factory); shared so that a call outlives unregistering
  std::map<std::string, std::shared_ptr<const RawFactory>> factories;
  mutable std::mutex mu;
};

PluginRegistry::PluginRegistry() : impl_(std::make_unique<Impl>()) {}
PluginRegistry::~PluginRegistry() = default;

PluginRegistry& PluginRegistry::instance() {
  static PluginRegistry* reg = [] {
    auto* r = new PluginRegistry();  // never destroyed: plugin objects may outlive main's statics
    for (const auto& entry : default_search_path()) {
      std::error_code ec;
      if (fs::is_directory(entry, ec))
        r->load_folder(entry);
      else if (fs::is_regular_file(entry, ec)) {
        try {
          r->load_library(entry);
        } catch (const Error& e) {
          r->impl_->errors.push_back(e.what());
        }
      }
    }
    return r;
  }();
  return *reg;
}

std::vector<std::string> PluginRegistry::default_search_path() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("THROWKIT_PLUGIN_PATH"); env && *env) {
    std::string s = env;
    size_t pos = 0;
    while (pos <= s.size()) {
      size_t c = s.find(':', pos);
      std::string item = s.substr(pos, c == std::string::npos ? std::string::npos : c - pos);
      if (!item.empty()) out.push_back(item);
      if (c == std::string::npos) break;
      pos = c + 1;
    }
  }
  // The plugins shipped with the running library: <libdir>/throwkit/plugins once installed
  // (wherever the prefix was moved to), the build's plugin folder for the build tree's library.
  if (const auto& own = install_location().plugin_dir; !own.empty()) out.push_back(own);
  return out;
}

void PluginRegistry::load_library(const std::string& path) {
  std::lock_guard<std::mutex> lock(impl_->mu);
  const std::string fname = fs::path(path).filename().string();
  if (impl_->loaded_files.count(fname)) return;  // an earlier folder already provided it
  // API version check before ignition-plugin sees the library.
  void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) throw Error("plugin " + path + ": cannot be loaded: " + ::dlerror());
  using VersionFn = int (*)();
  auto fn = reinterpret_cast<VersionFn>(::dlsym(h, "throwkit_plugin_api_version"));
  if (!fn) {
    ::dlclose(h);
    throw Error("plugin " + path +
                ": not a throwkit plugin (no throwkit_plugin_api_version symbol; register it with "
                "THROWKIT_REGISTER_PLUGIN)");
  }
  const int v = fn();
  if (v != kPluginApiVersion) {
    ::dlclose(h);
    throw Error("plugin " + path + ": built against throwkit plugin API version " +
                std::to_string(v) + ", but this throwkit has API version " +
                std::to_string(kPluginApiVersion) + "; rebuild the plugin against this throwkit");
  }
  const Duplicate dup = find_duplicate(path, impl_->infos);
  if (dup.kind != Duplicate::Kind::none) {
    ::dlclose(h);
    if (dup.kind == Duplicate::Kind::same_file) return;  // the same library under another name
    impl_->conflicts.emplace(dup.class_name, dup.message);
    throw Error(dup.message);
  }
  auto names = impl_->loader.LoadLib(path);
  ::dlclose(h);  // the loader holds its own handle
  if (names.empty()) throw Error("plugin " + path + ": registers no plugin class");
  impl_->loaded_files.insert(fname);
  for (const auto& name : names) {
    PluginInfo info;
    info.library = fs::absolute(path).lexically_normal().string();
    info.class_name = name;
    for (const auto& [k, iface] : kKindInterface)
      if (impl_->loader.PluginsImplementing(iface).count(name)) info.interfaces.push_back(iface);
    for (const auto& alias : impl_->loader.AliasesOfPlugin(name)) {
      if (alias == name) continue;
      const std::string kind = kind_of(alias);
      if (!kKindInterface.count(kind)) continue;
      if (impl_->by_alias.count(alias)) {
        impl_->errors.push_back("plugin " + path + ": alias " + alias + " already provided by " +
                                impl_->infos[impl_->by_alias[alias]].library + "; ignored");
        continue;
      }
      PluginInfo ai = info;
      ai.alias = alias;
      ai.kind = kind;
      impl_->by_alias[alias] = impl_->infos.size();
      impl_->infos.push_back(ai);
    }
  }
}

void PluginRegistry::load_folder(const std::string& folder) {
  std::vector<fs::path> libs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const auto name = e.path().filename().string();
    if (e.is_regular_file() && name.rfind("lib", 0) == 0 && e.path().extension() == ".so")
      libs.push_back(e.path());
  }
  std::sort(libs.begin(), libs.end());
  for (const auto& p : libs) {
    try {
      load_library(p.string());
    } catch (const Error& err) {
      std::lock_guard<std::mutex> lock(impl_->mu);
      impl_->errors.push_back(err.what());
    }
  }
}

std::vector<PluginInfo> PluginRegistry::plugins() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  auto v = impl_->infos;
  std::sort(v.begin(), v.end(), [](auto& a, auto& b) { return a.alias < b.alias; });
  return v;
}

std::vector<std::string> PluginRegistry::aliases(const std::string& kind) const {
  std::vector<std::string> out;
  for (const auto& p : plugins())
    if (p.kind == kind) out.push_back(p.alias);
  return out;
}

const std::vector<std::string>& PluginRegistry::errors() const { return impl_->errors; }

std::string PluginRegistry::first_implementing(const std::string& iface) const {
  const std::vector<PluginInfo> all = plugins();  // alias order
  for (const auto& p : all)
    if (std::find(p.interfaces.begin(), p.interfaces.end(), iface) != p.interfaces.end() &&
        kKindInterface.count(p.kind) && kKindInterface.at(p.kind) == iface)
      return p.alias;
  std::string loaded;
  for (const auto& p : all) loaded += (loaded.empty() ? "" : ", ") + p.alias;
  std::string msg = "no loaded plugin implements " + iface + " (loaded plugins: " +
                    (loaded.empty() ? std::string("none") : loaded) + ")";
  if (!errors().empty()) msg += "; " + std::to_string(errors().size()) + " libraries failed to load (see `throwkit plugins`)";
  msg += "; set THROWKIT_PLUGIN_PATH to add plugin folders";
  throw Error(msg);
}

std::shared_ptr<Plugin> PluginRegistry::create_raw(const std::string& alias,
                                                   const std::string& iface) const {
  const std::string kind = kind_of(alias);
  auto list_of = [&](const std::string& k) {
    std::string s;
    for (const auto& a : aliases(k)) s += (s.empty() ? "" : ", ") + a;
    return s.empty() ? std::string("none loaded") : s;
  };
  std::string expected_kind;
  for (auto& [k, i] : kKindInterface)
    if (i == iface) expected_kind = k;
  std::unique_lock<std::mutex> lock(impl_->mu);
  auto it = impl_->by_alias.find(alias);
  if (it == impl_->by_alias.end() || kind != expected_kind) {
    lock.unlock();
    std::string msg = "unknown " + expected_kind + " plugin '" + alias + "'; available " +
                      expected_kind + " plugins: " + list_of(expected_kind);
    if (!errors().empty()) msg += " (" + std::to_string(errors().size()) + " libraries failed to load; see `throwkit plugins`)";
    msg += "; set THROWKIT_PLUGIN_PATH to add plugin folders";
    throw Error(msg);
  }
  const std::string cls = impl_->infos[it->second].class_name;
  if (auto f = impl_->factories.find(alias); f != impl_->factories.end()) {
    const std::shared_ptr<const RawFactory> factory = f->second;
    lock.unlock();  // the factory may take other locks (the Python GIL)
    std::shared_ptr<Plugin> made = (*factory)();
    if (!made) throw Error("plugin '" + alias + "' (" + cls + "): its factory returned no instance");
    return made;
  }
  if (auto c = impl_->conflicts.find(cls); c != impl_->conflicts.end()) {
    const std::string msg = "cannot create plugin '" + alias + "': " + c->second;
    lock.unlock();
    throw Error(msg);
  }
  auto ptr = impl_->loader.Instantiate(cls);
  lock.unlock();
  if (!ptr || !ptr->HasInterface(iface))
    throw Error("plugin '" + alias + "' (" + cls + ") does not implement " + iface);
  auto base = ptr->QueryInterfaceSharedPtr<Plugin>();
  if (!base)
    throw Error("plugin '" + alias + "' (" + cls +
                ") was not registered with THROWKIT_REGISTER_PLUGIN (missing throwkit::Plugin interface)");
  return base;
}

void PluginRegistry::throw_empty_factory(const std::string& alias) {
  throw Error("register_factory: the factory for '" + alias + "' is empty");
}

void PluginRegistry::register_raw(const std::string& alias, const std::string& iface, RawFactory factory,
                                  const std::string& origin, bool replace) {
  const std::string kind = kind_of(alias);
  const auto k = kKindInterface.find(kind);
  if (k == kKindInterface.end() || k->second != iface || alias.size() <= kind.size() + 1) {
    std::string expected;
    for (const auto& [name, i] : kKindInterface)
      if (i == iface) expected = name;
    throw Error("register_factory: alias '" + alias + "' must be '" + expected + "/<name>' for a " + iface +
                " (the kind prefix selects the interface)");
  }
  std::shared_ptr<const RawFactory> old;  // released after the lock (its destructor may take the GIL)
  std::lock_guard<std::mutex> lock(impl_->mu);
  if (auto it = impl_->by_alias.find(alias); it != impl_->by_alias.end()) {
    const bool ours = impl_->factories.count(alias) > 0;
    if (!ours || !replace)
      throw Error("register_factory: alias '" + alias + "' is already provided by " + impl_->infos[it->second].library +
                  (ours ? " (pass replace=true to replace it)" : "; choose another name"));
    PluginInfo& info = impl_->infos[it->second];
    info.library = info.class_name = origin;
    old = std::exchange(impl_->factories[alias], std::make_shared<const RawFactory>(std::move(factory)));
    return;
  }
  PluginInfo info;
  info.alias = alias;
  info.kind = kind;
  info.library = info.class_name = origin;
  info.interfaces = {iface};
  impl_->by_alias[alias] = impl_->infos.size();
  impl_->infos.push_back(info);
  impl_->factories[alias] = std::make_shared<const RawFactory>(std::move(factory));
}

bool PluginRegistry::unregister_factory(const std::string& alias) {
  std::shared_ptr<const RawFactory> old;  // released after the lock (its destructor may take the GIL)
  std::lock_guard<std::mutex> lock(impl_->mu);
  const auto f = impl_->factories.find(alias);
  if (f == impl_->factories.end()) return false;
  old = std::move(f->second);
  impl_->factories.erase(f);
  const std::size_t gone = impl_->by_alias.at(alias);
  impl_->infos.erase(impl_->infos.begin() + static_cast<std::ptrdiff_t>(gone));
  impl_->by_alias.erase(alias);
  for (auto& [a, index] : impl_->by_alias)
    if (index > gone) --index;
  return true;
}

}  // namespace throwkit
