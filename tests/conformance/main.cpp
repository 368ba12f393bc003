// throwkit-conformance: runs the interface conformance suites on plugins.
//   throwkit-conformance --spec specs/flight_gravity.yaml      (one spec file; see README.md)
//   throwkit-conformance libmy_plugin.so [--config my.yaml]     (every alias the library registers)
// Remaining arguments go to GoogleTest (--gtest_filter=...).
#include <filesystem>
#include <iostream>
#include <map>

#include "spec.hpp"
#include "throwkit/install_paths.hpp"

namespace throwkit::conformance {
namespace fs = std::filesystem;

std::vector<Spec>& all_specs() {
  static std::vector<Spec> s;
  return s;
}

std::vector<Spec> specs_of_kind(const std::string& kind) {
  std::vector<Spec> out;
  for (const auto& s : all_specs())
    if (s.kind == kind) out.push_back(s);
  return out;
}

throwkit::Setup& setup_for(const Spec& spec, bool with_brt) {
  static std::map<std::pair<std::string, bool>, std::shared_ptr<Setup>> cache;
  auto key = std::make_pair(spec.config, with_brt);
  auto it = cache.find(key);
  if (it != cache.end()) return *it->second;
  Config cfg = load_config(spec.config);
  // Only the robot, object and (for the BRT) flight model of the config are needed; build the
  // flight model by hand so the config's other plugins are not required here.
  auto s = make_setup(cfg, SetupOptions{.load_plugins = false, .progress = false});
  if (with_brt) {
    s->flight = PluginRegistry::instance().create<FlightModel>(cfg.flight.alias);
    s->flight->configure(s->ctx, plugin_params(cfg.flight, cfg.file));
    s->ctx.flight = s->flight;
    s->brt = setup_brt(*s, false);
    s->ctx.brt = s->brt;
  }
  return *(cache[key] = std::move(s));
}

std::string spec_test_name(const ::testing::TestParamInfo<Spec>& info) {
  std::string n = info.param.name;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

// The shipped panda_ball.yaml of the running libthrowkit (share/throwkit, or the source tree).
std::string default_config() {
  for (const auto& p : throwkit::data_file_candidates("configs/panda_ball.yaml"))
    if (fs::exists(p)) return p;
  return "";
}

Spec read_spec_file(const std::string& file) {
  YamlReader r = YamlReader::load_file(file);
  Spec s;
  s.file = r.file();
  s.alias = r.get_string("alias");
  s.kind = s.alias.substr(0, s.alias.find('/'));
  s.name = r.get_string("name", s.alias);
  if (r.has("config")) {
    // relative to the spec file, else where load_config looks (the shipped data folder)
    std::string c = r.get_string("config");
    std::vector<std::string> tried{(fs::path(s.file).parent_path() / c).string()};
    for (const auto& p : throwkit::data_file_candidates(c)) tried.push_back(p);
    std::string list;
    for (const auto& p : tried) {
      if (s.config.empty() && fs::exists(p)) s.config = p;
      list += (list.empty() ? "" : ", ") + p;
    }
    if (s.config.empty()) r.fail("config", "file not found: " + c + " (tried " + list + ")");
  } else {
    s.config = default_config();
  }
  s.params = r.raw("params");
  r.finish();
  return s;
}

}  // namespace throwkit::conformance

int main(int argc, char** argv) {
  using namespace throwkit::conformance;
  std::vector<char*> gtest_args{argv[0]};
  std::vector<std::string> libs, spec_files;
  std::string config;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--spec" && i + 1 < argc) spec_files.push_back(argv[++i]);
    else if (a == "--config" && i + 1 < argc) config = argv[++i];
    else if (a == "--help" || a == "-h") {
      std::cout << "usage: throwkit-conformance [--spec SPEC.yaml]... [PLUGIN.so]... [--config CONFIG.yaml] [gtest flags]\n"
                   "Runs the throwkit interface conformance suites on the given plugins.\n";
      return 0;
    } else if (a.rfind("--gtest", 0) == 0) gtest_args.push_back(argv[i]);
    else libs.push_back(a);
  }
  try {
    for (const auto& f : spec_files) all_specs().push_back(read_spec_file(f));
    auto& reg = throwkit::PluginRegistry::instance();
    for (const auto& lib : libs) {
      auto before = reg.plugins();
      reg.load_library(lib);
      std::string cfg = config.empty() ? default_config() : config;
      if (cfg.empty()) throw throwkit::Error("no config found: pass --config CONFIG.yaml");
      int found = 0;
      for (const auto& p : reg.plugins()) {
        if (std::filesystem::path(p.library).filename() != std::filesystem::path(lib).filename()) continue;
        Spec s;
        s.alias = p.alias;
        s.kind = p.kind;
        s.name = p.alias;
        s.config = cfg;
        s.file = lib;
        all_specs().push_back(s);
        ++found;
      }
      if (!found) throw throwkit::Error(lib + ": no throwkit plugin aliases found in this library");
    }
    if (all_specs().empty()) {
      std::cerr << "throwkit-conformance: nothing to test (pass --spec SPEC.yaml or PLUGIN.so)\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "throwkit-conformance: error: " << e.what() << "\n";
    return 1;
  }
  for (const auto& s : all_specs())
    std::cout << "conformance: " << s.alias << " (" << s.kind << ") with " << s.config << "\n";
  int gargc = static_cast<int>(gtest_args.size());
  ::testing::InitGoogleTest(&gargc, gtest_args.data());
  return RUN_ALL_TESTS();
}
