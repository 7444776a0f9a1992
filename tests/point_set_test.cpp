// Reading and writing text point sets.
#include "otvec/errors.h"
#include "otvec/point_set.h"

#include <gtest/gtest.h>

#include <sstream>

using namespace otvec;

namespace {
PointSet read(const std::string& text) {
  std::istringstream in(text);
  return read_point_set(in, "pts.txt");
}
std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}
} // namespace

// Every accepted form: spaces, tabs, commas, masses, comments and blank lines.
TEST(PointSet, ReadsEveryValidForm) {
  PointSet s = read("# header\n1 2\n\n3\t4\t0.5\n5,6,2  # trailing\n  7 ,  8 \r\n-1e3 +2.5e-1\n");
  ASSERT_EQ(s.points.size(), 5u);
  EXPECT_DOUBLE_EQ(s.points[0].x, 1);
  EXPECT_DOUBLE_EQ(s.points[0].mass, 1);
  EXPECT_DOUBLE_EQ(s.points[1].mass, 0.5);
  EXPECT_DOUBLE_EQ(s.points[2].y, 6);
  EXPECT_DOUBLE_EQ(s.points[2].mass, 2);
  EXPECT_DOUBLE_EQ(s.points[3].x, 7);
  EXPECT_DOUBLE_EQ(s.points[3].y, 8);
  EXPECT_DOUBLE_EQ(s.points[4].x, -1000);
  EXPECT_DOUBLE_EQ(s.points[4].y, 0.25);
  EXPECT_DOUBLE_EQ(s.total_mass(), 1 + 0.5 + 2 + 1 + 1);
}

// Each bad line is rejected with the file name and its line number.
TEST(PointSet, RejectsBadLinesWithTheirLineNumber) {
  EXPECT_NE(error_of("1 2\nx 3\n").find("pts.txt': line 2: x 'x' is not a number"), std::string::npos);
  EXPECT_NE(error_of("1 2\n3 4\n5\n").find("line 3: missing coordinate"), std::string::npos);
  EXPECT_NE(error_of("1 nan\n").find("line 1"), std::string::npos);
  EXPECT_NE(error_of("1 nan\n").find("not finite"), std::string::npos);
  EXPECT_NE(error_of("\n\ninf 2\n").find("line 3"), std::string::npos);
  EXPECT_NE(error_of("1 2 0\n").find("line 1: mass 0 is not positive"), std::string::npos);
  EXPECT_NE(error_of("1 2 -3\n").find("not positive"), std::string::npos);
  EXPECT_NE(error_of("1 2 3 4\n").find("too many fields"), std::string::npos);
  EXPECT_NE(error_of("1 2abc\n").find("not a number"), std::string::npos);
  EXPECT_NE(error_of("1 1e999\n").find("line 1"), std::string::npos);
}

// A set with no point at all is an error naming the file.
TEST(PointSet, RejectsAnEmptySet) {
  EXPECT_NE(error_of("").find("'pts.txt': no points"), std::string::npos);
  EXPECT_NE(error_of("# only a comment\n\n").find("no points"), std::string::npos);
}

// A missing file is an IoError naming it.
TEST(PointSet, MissingFileIsAnIoError) {
  try {
    read_point_set_file("/nonexistent/dir/p.xy");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/p.xy"), std::string::npos);
  }
}

// What write_point_set writes reads back identically.
TEST(PointSet, WritesWhatItReads) {
  PointSet s = read("0.1 0.2 0.3\n1e-300 -5e200 7\n3.141592653589793 2 1\n");
  std::ostringstream out;
  write_point_set(out, s);
  PointSet t = read(out.str());
  ASSERT_EQ(t.points.size(), s.points.size());
  for (size_t i = 0; i < s.points.size(); ++i) {
    EXPECT_EQ(t.points[i].x, s.points[i].x);
    EXPECT_EQ(t.points[i].y, s.points[i].y);
    EXPECT_EQ(t.points[i].mass, s.points[i].mass);
  }
}
