#include "throwkit/install_paths.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <system_error>

#include "throwkit/build_paths.hpp"
#include "throwkit/error.hpp"

namespace throwkit {
namespace fs = std::filesystem;

namespace {
std::string real_path(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::canonical(p, ec);
  return ec ? std::string() : r.string();
}

InstallLocation locate() {
  InstallLocation loc;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<const void*>(&install_location), &info) && info.dli_fname)
    loc.library = real_path(info.dli_fname);
  if (loc.library.empty()) return loc;
  const std::string built = real_path(build_paths::kLibraryBuildFile);
  loc.build_tree = !built.empty() && built == loc.library;
  if (loc.build_tree) {
    loc.plugin_dir = build_paths::kPluginBuildDir;
    loc.data_dir = build_paths::kSourceDir;
  } else {
    const fs::path libdir = fs::path(loc.library).parent_path();
    loc.plugin_dir = (libdir / build_paths::kPluginDirFromLibDir).lexically_normal().string();
    loc.data_dir = (libdir / build_paths::kDataDirFromLibDir).lexically_normal().string();
  }
  return loc;
}
}  // namespace

const InstallLocation& install_location() {
  static const InstallLocation loc = locate();
  return loc;
}

std::vector<std::string> data_file_candidates(const std::string& path, bool also_configs) {
  const fs::path p(path);
  std::vector<std::string> out{fs::absolute(p).lexically_normal().string()};
  const std::string& data = install_location().data_dir;
  if (p.is_absolute() || data.empty()) return out;
  out.push_back((fs::path(data) / p).lexically_normal().string());
  if (also_configs && !p.has_parent_path())
    out.push_back((fs::path(data) / "configs" / p).lexically_normal().string());
  return out;
}

std::string find_data_file(const std::string& path, bool also_configs) {
  const auto tried = data_file_candidates(path, also_configs);
  std::error_code ec;
  for (const auto& c : tried)
    if (fs::is_regular_file(c, ec)) return c;
  std::string msg = path + ": file not found; tried";
  for (size_t i = 0; i < tried.size(); ++i) msg += (i ? ", " : " ") + tried[i];
  if (install_location().data_dir.empty())
    msg += " (the location of libthrowkit is unknown, so its data folder was not searched)";
  else if (!fs::path(path).is_absolute())
    msg += std::string(" (relative paths are tried against the working directory, then the ") +
           (install_location().build_tree ? "source tree" : "installed share/throwkit folder") + ")";
  throw Error(msg);
}

}  // namespace throwkit
