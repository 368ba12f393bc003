// Tracks CSV reading (throwkit_apps/flight_tracks.hpp): what it accepts, and that every bad
// input is refused with a message naming the line and the column.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "throwkit/error.hpp"
#include "throwkit_apps/flight_tracks.hpp"

using namespace throwkit;
using namespace throwkit::learning;
using ::testing::HasSubstr;

namespace {

std::string write_csv(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("throwkit_tracks_" + name + ".csv");
  std::ofstream(p) << text;
  return p.string();
}

// n samples of throw `id` starting at time t0, one per line.
std::string rows(const std::string& id, int n, double t0 = 0) {
  std::string s;
  for (int i = 0; i < n; ++i)
    s += id + "," + std::to_string(t0 + 0.01 * i) + "," + std::to_string(0.1 * i) + ",0," + std::to_string(1 - 0.01 * i) + "\n";
  return s;
}

// Throw B's 8 samples in the column order z,quality,t,x,y,throw.
std::string b_rows() {
  std::string s;
  for (int i = 0; i < 8; ++i) s += "1,0," + std::to_string(3.0 + 0.01 * i) + ",0,0,B\n";
  return s;
}

std::string error_of(const std::string& name, const std::string& text) {
  const std::string f = write_csv(name, text);
  try {
    read_tracks_csv(f);
  } catch (const Error& e) {
    std::filesystem::remove(f);
    return e.what();
  }
  std::filesystem::remove(f);
  return "(no error)";
}

}  // namespace

TEST(FlightTracks, ReadsThrowsWithCommentsExtraColumnsAndOffsets) {
  const std::string f = write_csv("ok", "# synthetic\n\nz,quality,t,x,y,throw\n0.5,1,10.0,1,2,A\n0.6,1,10.01,1.1,2,A\n" +
                                            std::string("0.7,1,10.02,1.2,2,A\n0.8,1,10.03,1.3,2,A\n0.9,1,10.04,1.4,2,A\n") +
                                            "1.0,1,10.05,1.5,2,A\n1.1,1,10.06,1.6,2,A\n1.2,1,10.07,1.7,2,A\n" + b_rows());
  const auto t = read_tracks_csv(f);
  std::filesystem::remove(f);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].id, "A");
  EXPECT_EQ(t[0].t.size(), 8u);
  EXPECT_DOUBLE_EQ(t[0].t[0], 0.0);
  EXPECT_NEAR(t[0].t[7], 0.07, 1e-12);
  EXPECT_DOUBLE_EQ(t[0].t_offset, 10.0);
  EXPECT_DOUBLE_EQ(t[0].p[1].x(), 1.1);
  EXPECT_DOUBLE_EQ(t[0].p[1].z(), 0.6);
  EXPECT_EQ(t[0].line[0], 4);
  EXPECT_EQ(t[1].id, "B");
}

TEST(FlightTracks, WriteThenReadRoundTrips) {
  const std::string f1 = write_csv("rt1", "throw,t,x,y,z\n" + rows("A", 9, 0.5));
  const auto a = read_tracks_csv(f1);
  const std::string f2 = (std::filesystem::temp_directory_path() / "throwkit_tracks_rt2.csv").string();
  write_tracks_csv(f2, a, {"a comment"});
  const auto b = read_tracks_csv(f2);
  ASSERT_EQ(b.size(), 1u);
  ASSERT_EQ(b[0].t.size(), 9u);
  for (size_t i = 0; i < 9; ++i) {
    EXPECT_NEAR(b[0].t[i], a[0].t[i], 1e-9);
    EXPECT_NEAR((b[0].p[i] - a[0].p[i]).norm(), 0, 1e-9);
  }
  std::filesystem::remove(f1);
  std::filesystem::remove(f2);
}

TEST(FlightTracks, MissingColumnNamesTheColumn) {
  const std::string e = error_of("missing", "throw,t,x,y\nA,0,0,0\n");
  EXPECT_THAT(e, HasSubstr(":1:"));
  EXPECT_THAT(e, HasSubstr("lacks column 'z'"));
}

TEST(FlightTracks, NaNNamesLineAndColumn) {
  const std::string e = error_of("nan", "throw,t,x,y,z\n" + rows("A", 3) + "A,0.03,nan,0,1\n" + rows("A", 5, 0.04));
  EXPECT_THAT(e, HasSubstr(":5: column 'x' (column 3)"));
  EXPECT_THAT(e, HasSubstr("not finite"));
}

TEST(FlightTracks, NonNumberAndEmptyFieldNameLineAndColumn) {
  EXPECT_THAT(error_of("text", "throw,t,x,y,z\nA,0,0,abc,1\n"), HasSubstr(":2: column 'y' (column 4)"));
  EXPECT_THAT(error_of("empty", "throw,t,x,y,z\nA,0,0,,1\n"), HasSubstr(":2: column 'y' (column 4) is empty"));
  EXPECT_THAT(error_of("short", "throw,t,x,y,z\nA,0,0\n"), HasSubstr(":2: 3 fields"));
}

TEST(FlightTracks, NonMonotonicTimeNamesLineAndColumn) {
  const std::string e = error_of("time", "throw,t,x,y,z\n" + rows("A", 4) + "A,0.02,0,0,1\n" + rows("A", 4, 0.05));
  EXPECT_THAT(e, HasSubstr(":6: column 't' (column 2)"));
  EXPECT_THAT(e, HasSubstr("does not increase"));
  EXPECT_THAT(e, HasSubstr("line 5"));
}

TEST(FlightTracks, TooFewPointsNamesTheThrowAndItsLines) {
  const std::string e = error_of("few", "throw,t,x,y,z\n" + rows("A", 8) + rows("B", 5));
  EXPECT_THAT(e, HasSubstr(":10: throw 'B' has 5 samples (lines 10-14)"));
  EXPECT_THAT(e, HasSubstr("at least 8"));
}

TEST(FlightTracks, EmptyFileAndHeaderOnlyAreRefused) {
  EXPECT_THAT(error_of("nohdr", "# nothing\n"), HasSubstr("no header line"));
  EXPECT_THAT(error_of("hdronly", "throw,t,x,y,z\n"), HasSubstr("no samples"));
}
