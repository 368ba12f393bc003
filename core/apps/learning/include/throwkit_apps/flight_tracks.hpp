#pragma once
// Tracked flights of a thrown object: what a motion-capture system or a video tool (the
// deliverable's Kinovea) gives, one CSV row per sample.
//
//   throw,t,x,y,z          header line (required); metres and seconds, world frame, z up
//   A,0.000,0.512,0.003,0.801
//   A,0.00833,0.531,0.004,0.829
//   ...
//
// Accepted beyond the five columns: the columns in any order, further columns (ignored, e.g. a
// tracker's residual or marker count), lines starting with '#' (comments) and blank lines, throw
// ids of any text without commas, a throw's rows anywhere in the file (its samples must be in
// increasing time where they appear), and times that start anywhere (each throw is shifted so its
// first sample is at t = 0).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace throwkit::learning {

struct Track {
  std::string id;                    ///< the CSV's throw column
  std::vector<double> t;             ///< s, from 0 (first sample), strictly increasing
  std::vector<Eigen::Vector3d> p;    ///< m, world frame, z up
  std::vector<int> line;             ///< CSV line of each sample (1-based), for messages
  double t_offset = 0;               ///< the first sample's time in the file (s)
};

/// Fewest samples a track must have to be fitted (6 initial-state unknowns plus redundancy).
inline constexpr int kMinTrackSamples = 8;

/// Reads a tracks CSV (format above). Throws throwkit::Error naming the file, the line and the
/// column: a missing header column, an empty or non-numeric or non-finite value, a row with too
/// few fields, a time that does not increase within a throw, a throw with fewer than
/// kMinTrackSamples samples, a file with no samples.
std::vector<Track> read_tracks_csv(const std::string& path);

/// Writes tracks as a CSV the reader accepts, after `comments` (each written as "# ..."), with
/// 6 decimals. Written to a temporary file and renamed, so no half-written file is left.
void write_tracks_csv(const std::string& path, const std::vector<Track>& tracks,
                      const std::vector<std::string>& comments);

}  // namespace throwkit::learning
