#pragma once
// Small file helpers of the learning library (private).
#include <string>

namespace throwkit::learning::detail {

/// Writes `text` to `path` through `path.tmp` and a rename: the file is either the old one or the
/// whole new one. Throws throwkit::Error naming the path.
void write_text_atomic(const std::string& path, const std::string& text);

/// A number as text with up to 10 significant digits, for messages.
std::string num(double v);

}  // namespace throwkit::learning::detail
