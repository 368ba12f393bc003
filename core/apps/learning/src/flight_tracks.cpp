// Tracks CSV: strict reading (every error names file, line and column) and atomic writing.
#include "throwkit_apps/flight_tracks.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "text_io.hpp"
#include "throwkit/error.hpp"
#include "throwkit/format.hpp"
#include "throwkit/input_file.hpp"

namespace throwkit::learning {

namespace detail {
void write_text_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw Error("cannot write " + path + " (writing " + tmp + " failed: check the folder exists and is writable)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error("cannot write " + path + " (renaming " + tmp + " failed)");
  }
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}
}  // namespace detail

namespace {

using detail::num;

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  std::stringstream ss(line);
  while (std::getline(ss, cur, ',')) {
    const auto b = cur.find_first_not_of(" \t\r");
    const auto e = cur.find_last_not_of(" \t\r");
    f.push_back(b == std::string::npos ? std::string() : cur.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

bool blank_or_comment(const std::string& line) {
  const auto b = line.find_first_not_of(" \t\r");
  return b == std::string::npos || line[b] == '#';
}

struct Columns {
  int id = -1, t = -1, x = -1, y = -1, z = -1;
  int needed() const { return std::max({id, t, x, y, z}) + 1; }
};

Columns parse_header(const std::string& path, int line_no, const std::string& line) {
  const auto f = split_fields(line);
  Columns c;
  int* slots[] = {&c.id, &c.t, &c.x, &c.y, &c.z};
  const char* names[] = {"throw", "t", "x", "y", "z"};
  for (int i = 0; i < int(f.size()); ++i)
    for (int k = 0; k < 5; ++k)
      if (f[i] == names[k]) {
        if (*slots[k] >= 0)
          throw Error(path + ":" + std::to_string(line_no) + ": column '" + names[k] + "' appears twice in the header (columns " +
                      std::to_string(*slots[k] + 1) + " and " + std::to_string(i + 1) + ")");
        *slots[k] = i;
      }
  for (int k = 0; k < 5; ++k)
    if (*slots[k] < 0)
      throw Error(path + ":" + std::to_string(line_no) + ": the header lacks column '" + names[k] + "' (header: " +
                  quote_for_message(line, 120) + "); expected the columns throw,t,x,y,z (metres, seconds, z up)");
  return c;
}

double parse_number(const std::string& path, int line_no, int col, const char* name, const std::string& text) {
  const std::string where = path + ":" + std::to_string(line_no) + ": column '" + name + "' (column " + std::to_string(col + 1) + ")";
  if (text.empty()) throw Error(where + " is empty; expected a number");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE)
    throw Error(where + ": " + quote_for_message(text, 40) + " is not a number");
  if (!std::isfinite(v)) throw Error(where + ": " + quote_for_message(text, 40) + " is not finite; drop the sample or the throw");
  return v;
}

}  // namespace

std::vector<Track> read_tracks_csv(const std::string& path) {
  const std::string text = read_input_file(path, kMaxTableBytes, "tracks CSV");
  std::stringstream in(text);
  std::string line;
  int line_no = 0;
  bool have_header = false;
  Columns c;
  std::vector<Track> tracks;
  std::map<std::string, size_t> index;
  while (std::getline(in, line)) {
    ++line_no;
    if (blank_or_comment(line)) continue;
    if (!have_header) {
      c = parse_header(path, line_no, line);
      have_header = true;
      continue;
    }
    const auto f = split_fields(line);
    if (int(f.size()) < c.needed())
      throw Error(path + ":" + std::to_string(line_no) + ": " + std::to_string(f.size()) + " fields, but the header puts a column at position " +
                  std::to_string(c.needed()) + " (missing values?)");
    const std::string& id = f[c.id];
    if (id.empty()) throw Error(path + ":" + std::to_string(line_no) + ": column 'throw' (column " + std::to_string(c.id + 1) + ") is empty");
    const double t = parse_number(path, line_no, c.t, "t", f[c.t]);
    const Eigen::Vector3d p(parse_number(path, line_no, c.x, "x", f[c.x]), parse_number(path, line_no, c.y, "y", f[c.y]),
                            parse_number(path, line_no, c.z, "z", f[c.z]));
    auto [it, fresh] = index.emplace(id, tracks.size());
    if (fresh) tracks.push_back(Track{id, {}, {}, {}, t});
    Track& tr = tracks[it->second];
    if (!tr.t.empty() && !(t - tr.t_offset > tr.t.back()))
      throw Error(path + ":" + std::to_string(line_no) + ": column 't' (column " + std::to_string(c.t + 1) + "): time " + num(t) +
                  " s of throw '" + id + "' does not increase (its previous sample, line " + std::to_string(tr.line.back()) + ", is at " +
                  num(tr.t.back() + tr.t_offset) + " s); sort each throw's samples by time and drop duplicates");
    tr.t.push_back(t - tr.t_offset);
    tr.p.push_back(p);
    tr.line.push_back(line_no);
  }
  if (!have_header) throw Error(path + ": no header line; expected the columns throw,t,x,y,z");
  if (tracks.empty()) throw Error(path + ": the header is followed by no samples");
  for (const Track& tr : tracks)
    if (int(tr.t.size()) < kMinTrackSamples)
      throw Error(path + ":" + std::to_string(tr.line.front()) + ": throw '" + tr.id + "' has " + std::to_string(tr.t.size()) +
                  " samples (lines " + std::to_string(tr.line.front()) + "-" + std::to_string(tr.line.back()) + "); at least " +
                  std::to_string(kMinTrackSamples) + " are needed to fit its initial state; drop the throw or track it longer");
  return tracks;
}

void write_tracks_csv(const std::string& path, const std::vector<Track>& tracks, const std::vector<std::string>& comments) {
  std::ostringstream os;
  for (const auto& c : comments) os << "# " << c << "\n";
  os << "throw,t,x,y,z\n";
  for (const Track& tr : tracks)
    for (size_t i = 0; i < tr.t.size(); ++i)
      os << tr.id << "," << fmt_decimal(tr.t[i] + tr.t_offset, 6) << "," << fmt_decimal(tr.p[i].x(), 6) << ","
         << fmt_decimal(tr.p[i].y(), 6) << "," << fmt_decimal(tr.p[i].z(), 6) << "\n";
  detail::write_text_atomic(path, os.str());
}

}  // namespace throwkit::learning
