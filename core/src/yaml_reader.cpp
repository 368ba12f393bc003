#include "throwkit/yaml_reader.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <yaml-cpp/depthguard.h>

#include "throwkit/input_file.hpp"

namespace throwkit {
namespace fs = std::filesystem;

YamlReader::YamlReader(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap())
    throw Error(file_ + ": " + (path_.empty() ? std::string("document") : path_) +
                " must be a mapping of key: value");
  if (!node_ || !node_.IsMap()) return;
  // yaml-cpp keeps both pairs of a repeated key (a lookup finds the first): refuse it
  std::map<std::string, int> line_of;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) continue;
    const int line = kv.first.Mark().line + 1;
    const auto [it, fresh] = line_of.emplace(kv.first.Scalar(), line);
    if (!fresh)
      throw Error(where(kv.first.Scalar().size() > 200 ? quote_for_message(kv.first.Scalar()) : kv.first.Scalar()) +
                  ": duplicate key" +
                  (line > 0 ? " (lines " + std::to_string(it->second) + " and " + std::to_string(line) + ")" : "") +
                  "; give each key once");
  }
}

YamlReader YamlReader::load_file(const std::string& file) {
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw Error(quote_for_message(file) + (ec && ec != std::errc::no_such_file_or_directory
                                               ? ": cannot use the path (" + ec.message() + ")"
                                               : std::string(": file not found")));
  const std::string text = read_input_file(file, kMaxYamlBytes, "YAML");
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's message for it is "bad file", which misleads
    throw Error(file + ": malformed YAML at line " + std::to_string(e.mark.line + 1) + ", column " +
                std::to_string(e.mark.column + 1) + ": nested too deeply (yaml-cpp stops at " + std::to_string(e.depth()) +
                " parser levels; brackets or indentation); a throwkit YAML needs a few levels");
  } catch (const YAML::Exception& e) {
    throw Error(file + ": malformed YAML at line " + std::to_string(e.mark.line + 1) + ", column " +
                std::to_string(e.mark.column + 1) + ": " + quote_for_message(e.msg));
  }
  return YamlReader(n, fs::absolute(file).lexically_normal().string(), "");
}

std::string YamlReader::where(const std::string& key) const {
  return file_ + ": " + (path_.empty() ? key : path_ + "." + key);
}

void YamlReader::fail(const std::string& key, const std::string& msg) const {
  throw Error(where(key) + ": " + msg);
}

bool YamlReader::has(const std::string& key) const {
  if (!node_ || !node_.IsMap()) return false;
  const YAML::Node& map = node_;
  YAML::Node n = map[key];
  return n.IsDefined() && !n.IsNull();
}

YAML::Node YamlReader::get(const std::string& key) const {
  read_.insert(key);
  if (!node_ || !node_.IsMap()) return YAML::Node();
  const YAML::Node& map = node_;  // const lookup: never inserts
  YAML::Node n = map[key];
  return n.IsDefined() ? n : YAML::Node();  // a missing key reads as a null node
}

void YamlReader::ignore(const std::string& key) const { read_.insert(key); }

static double to_double(const YamlReader& r, const std::string& key, const YAML::Node& n) {
  if (!n.IsScalar()) r.fail(key, "expected a number");
  const std::string s = n.Scalar();
  double v;
  if (s == ".nan" || s == ".NaN" || s == ".NAN" || s == ".inf" || s == "-.inf" || s == ".Inf" ||
      s == "-.Inf")
    r.fail(key, "expected a finite number, got " + quote_for_message(s));
  try {
    size_t used = 0;
    v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
  } catch (const std::exception&) {
    r.fail(key, "expected a number, got " + quote_for_message(s));
  }
  if (!std::isfinite(v)) r.fail(key, "expected a finite number, got " + quote_for_message(s));
  return v;
}

double YamlReader::get_double(const std::string& key) const {
  auto n = get(key);
  if (!n || n.IsNull()) fail(key, "missing required number");
  return to_double(*this, key, n);
}

double YamlReader::get_double(const std::string& key, double def) const {
  auto n = get(key);
  if (!n || n.IsNull()) return def;
  return to_double(*this, key, n);
}

double YamlReader::get_double_in(const std::string& key, double def, double lo, double hi) const {
  double v = get_double(key, def);
  if (!(v >= lo && v <= hi)) {
    std::ostringstream os;
    os << "value " << v << " is out of range; expected a number in [" << lo << ", " << hi << "]";
    fail(key, os.str());
  }
  return v;
}

int YamlReader::get_int(const std::string& key, int def, int lo, int hi) const {
  auto n = get(key);
  if (!n || n.IsNull()) return def;
  if (!n.IsScalar()) fail(key, "expected an integer");
  long long v;
  try {
    size_t used = 0;
    v = std::stoll(n.Scalar(), &used);
    if (used != n.Scalar().size()) throw std::invalid_argument(n.Scalar());
  } catch (const std::exception&) {
    fail(key, "expected an integer, got " + quote_for_message(n.Scalar()));
  }
  if (v < lo || v > hi)
    fail(key, "value " + std::to_string(v) + " is out of range; expected an integer in [" +
                  std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(v);
}

bool YamlReader::get_bool(const std::string& key, bool def) const {
  auto n = get(key);
  if (!n || n.IsNull()) return def;
  if (!n.IsScalar()) fail(key, "expected true or false");
  const std::string& s = n.Scalar();
  if (s == "true" || s == "True" || s == "yes") return true;
  if (s == "false" || s == "False" || s == "no") return false;
  fail(key, "expected true or false, got " + quote_for_message(s));
}

std::string YamlReader::get_string(const std::string& key) const {
  auto n = get(key);
  if (!n || n.IsNull()) fail(key, "missing required string");
  if (!n.IsScalar()) fail(key, "expected a string");
  return n.Scalar();
}

std::string YamlReader::get_string(const std::string& key, const std::string& def) const {
  auto n = get(key);
  if (!n || n.IsNull()) return def;
  if (!n.IsScalar()) fail(key, "expected a string");
  return n.Scalar();
}

static std::vector<double> to_doubles(const YamlReader& r, const std::string& key,
                                      const YAML::Node& n, std::optional<size_t> size) {
  if (!n.IsSequence()) r.fail(key, "expected a list of numbers like [1, 2, 3]");
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i)
    out.push_back(to_double(r, key + "[" + std::to_string(i) + "]", n[i]));
  if (size && out.size() != *size)
    r.fail(key, "expected " + std::to_string(*size) + " numbers, got " + std::to_string(out.size()));
  return out;
}

std::vector<double> YamlReader::get_doubles(const std::string& key, std::optional<size_t> size) const {
  auto n = get(key);
  if (!n || n.IsNull()) fail(key, "missing required list of numbers");
  return to_doubles(*this, key, n, size);
}

std::vector<double> YamlReader::get_doubles(const std::string& key, const std::vector<double>& def,
                                            std::optional<size_t> size) const {
  auto n = get(key);
  if (!n || n.IsNull()) return def;
  return to_doubles(*this, key, n, size);
}

std::vector<std::string> YamlReader::get_strings(const std::string& key) const {
  auto n = get(key);
  std::vector<std::string> out;
  if (!n || n.IsNull()) return out;
  if (!n.IsSequence()) fail(key, "expected a list of strings");
  for (const auto& e : n) {
    if (!e.IsScalar()) fail(key, "expected a list of strings");
    out.push_back(e.Scalar());
  }
  return out;
}

std::string YamlReader::get_path(const std::string& key) const {
  std::string p = get_string(key);
  fs::path base = fs::path(file_).parent_path();
  fs::path full = fs::path(p).is_absolute() ? fs::path(p) : base / p;
  full = full.lexically_normal();
  std::error_code ec;  // fs::exists throws on a name too long for the file system
  if (!fs::exists(full, ec))
    fail(key, (ec && ec != std::errc::no_such_file_or_directory ? "cannot use the path (" + ec.message() + "): "
                                                                 : std::string("file not found: ")) +
                  quote_for_message(full.string()) + " (paths are relative to the YAML file's folder)");
  return full.string();
}

std::string YamlReader::get_path(const std::string& key, const std::string& def) const {
  if (!has(key)) {
    read_.insert(key);
    return def;
  }
  return get_path(key);
}

YamlReader YamlReader::child(const std::string& key) const {
  auto n = get(key);
  if (n && !n.IsNull() && !n.IsMap()) fail(key, "expected a mapping of key: value");
  return YamlReader(n ? n : YAML::Node(), file_, path_.empty() ? key : path_ + "." + key);
}

std::vector<YamlReader> YamlReader::children_seq(const std::string& key) const {
  auto n = get(key);
  std::vector<YamlReader> out;
  if (!n || n.IsNull()) return out;
  if (!n.IsSequence()) fail(key, "expected a list of mappings");
  const std::string base = path_.empty() ? key : path_ + "." + key;
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsMap()) fail(key + "[" + std::to_string(i) + "]", "expected a mapping");
    out.emplace_back(n[i], file_, base + "[" + std::to_string(i) + "]");
  }
  return out;
}

YAML::Node YamlReader::raw(const std::string& key) const { return get(key); }

void YamlReader::finish() const {
  if (!node_ || !node_.IsMap()) return;
  std::vector<std::string> known(read_.begin(), read_.end());
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar())  // "? [a, b]: 1" or "? {a: 1}": as<std::string>() would throw yaml-cpp's exception
      throw Error(file_ + ": " + (path_.empty() ? std::string("document") : path_) + ": a key at line " +
                  std::to_string(kv.first.Mark().line + 1) + " is a " + (kv.first.IsMap() ? "mapping" : "list") +
                  ", not a name (remove the '?' or the brackets around the key)");
    const std::string k = kv.first.Scalar();
    if (!read_.count(k)) {
      std::string list;
      for (auto& s : known) list += (list.empty() ? "" : ", ") + s;
      fail(k.size() > 200 ? quote_for_message(k) : k, "unknown key (known keys here: " + (list.empty() ? std::string("none") : list) + ")");
    }
  }
}

void require_finite(const Eigen::Ref<const Eigen::VectorXd>& v, const std::string& what) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw Error(what + "[" + std::to_string(i) + "] is not finite (" + std::to_string(v[i]) + ")");
}

void require_finite(double v, const std::string& what) {
  if (!std::isfinite(v)) throw Error(what + " is not finite (" + std::to_string(v) + ")");
}

}  // namespace throwkit
