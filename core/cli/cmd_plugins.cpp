// `throwkit plugins [--json]`: every loaded plugin with its kind, library and capabilities.
#include "command.hpp"
#include "throwkit/format.hpp"
#include "throwkit/plugin_list.hpp"
#include "throwkit/registry.hpp"

namespace throwkit::cli {
namespace {

CommandRegistration reg_plugins(10, [](CLI::App& app) {
  auto* cmd = app.add_subcommand("plugins", "List the loaded plugins: alias, kind, library, capabilities");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print JSON");
  cmd->callback([json] {
    auto& reg = PluginRegistry::instance();
    const nlohmann::json out = plugin_list_json();
    if (*json) {
      print_json({{"schema_version", kOutputSchemaVersion}, {"plugins", out}, {"errors", reg.errors()},
                  {"search_path", PluginRegistry::default_search_path()}});
    } else {
      for (const auto& p : out)
        std::cout << p["alias"].get<std::string>() << "  (" << p["kind"].get<std::string>() << ")  "
                  << p["library"].get<std::string>() << "\n    " << p["capabilities"].dump() << "\n";
      if (out.empty()) std::cout << "no plugins found\n";
      for (const auto& e : reg.errors()) std::cerr << "warning: " << e << "\n";
    }
  });
});

}  // namespace
}  // namespace throwkit::cli
