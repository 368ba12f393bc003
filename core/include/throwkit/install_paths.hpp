#pragma once
// Where the running libthrowkit.so is, and the folders that follow from it. Nothing here is an
// absolute path baked in at build time: an install prefix can be moved (or unpacked from the .deb
// anywhere) and the plugins and data are still found.
//
//   installed:  <libdir>/libthrowkit.so
//               <libdir>/throwkit/plugins/        plugin_dir
//               <prefix>/share/throwkit/          data_dir (configs/, robots/, objects/, tools/, data/)
//   build tree: the build's libthrowkit.so (recognised by comparing real paths with the one this
//               build made); plugin_dir is the build's plugin folder and data_dir the source tree.
#include <string>
#include <vector>

namespace throwkit {

struct InstallLocation {
  std::string library;     ///< real path of the running libthrowkit (empty if unknown)
  bool build_tree = false; ///< it is the build tree's own library
  std::string plugin_dir;  ///< the plugins shipped with this library
  std::string data_dir;    ///< configs, robots, objects, tools, data shipped with it
};

/// The running library's location (computed once; dladdr on a function of the library).
const InstallLocation& install_location();

/// Resolves a data file (config, robot, tool, ...) given as `path`: as given when it exists
/// (relative paths against the working directory), else, for a relative path, under
/// install_location().data_dir (and, when `also_configs`, under data_dir/configs for a bare file
/// name). Returns an absolute, normalised path. Throws throwkit::Error naming every place tried.
std::string find_data_file(const std::string& path, bool also_configs = false);

/// The places find_data_file would try for `path`, in order.
std::vector<std::string> data_file_candidates(const std::string& path, bool also_configs = false);

}  // namespace throwkit
