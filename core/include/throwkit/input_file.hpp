#pragma once
// Reading input files with bounded work: every file throwkit reads (config, limits, object and
// tool YAML, URDF, cache files, CSV logs) is opened through read_input_file, which refuses what
// is not a regular file (a FIFO would block forever, /dev/zero never ends, a directory has no
// content) and what exceeds a size limit, before reading a byte of it.
#include <cstdint>
#include <string>
#include <string_view>

namespace throwkit {

/// Size limits (bytes) of the files throwkit reads.
inline constexpr std::uintmax_t kMaxYamlBytes = 4u << 20;       ///< config, limits, object, tool YAML
inline constexpr std::uintmax_t kMaxUrdfBytes = 16u << 20;      ///< URDF (primitives only, no meshes)
inline constexpr std::uintmax_t kMaxTableBytes = 64u << 20;     ///< CSV logs, .npy tables
inline constexpr std::uintmax_t kMaxCacheBytes = 2048ull << 20; ///< offline artifacts (BRT, hedgehog)

/// The whole content of `path`. Throws throwkit::Error naming `what` ("config", "URDF", ...),
/// the path and the fix when it does not exist, is not a regular file (FIFO, character or block
/// device, socket, directory; a symbolic link is followed and its target checked), is larger
/// than `max_bytes` (the limit is in the message) or cannot be read. The file is opened
/// non-blocking and checked on the open descriptor, so a FIFO never blocks and a file swapped
/// after the check is still the one checked; a file that grows past the limit while it is read
/// is refused too.
std::string read_input_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what);

/// `s` quoted for an error message: whole when at most `max_chars` characters, else its first
/// `max_chars` characters followed by "... (N characters)".
std::string quote_for_message(std::string_view s, std::size_t max_chars = 200);

/// A byte count for messages: "4 MiB", "2048 MiB", "512 bytes".
std::string format_bytes(std::uintmax_t bytes);

}  // namespace throwkit
