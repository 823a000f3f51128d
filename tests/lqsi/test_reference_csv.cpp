// The planning reference CSV: accepted layout and errors naming row and column.
#include <gtest/gtest.h>

#include "walk/lqsi/reference_csv.hpp"

using namespace walk::lqsi;

namespace {

std::string errorOf(const std::string& text, double dt = 0.005) {
  try {
    parseReferenceCsv(text, "REF.csv", dt);
  } catch (const ReferenceCsvError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ReferenceCsv, ReadsColumnsInAnyOrder) {
  const ReferenceSamples r = parseReferenceCsv(
      "cog_z,t,zmp_y,zmp_x,zmp_z,extra\n0.2,0,0.01,0.1,0,7\n0.21,0.005,0.02,0.2,0,7\n"
      "0.22,0.01,0.03,0.3,0.001,7\n",
      "x.csv", 0.005);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_DOUBLE_EQ(r.zmp_x_m[2], 0.3);
  EXPECT_DOUBLE_EQ(r.zmp_y_m[1], 0.02);
  EXPECT_DOUBLE_EQ(r.cog_z_m[2], 0.22);
  EXPECT_DOUBLE_EQ(r.zmp_z_m[2], 0.001);
  EXPECT_DOUBLE_EQ(r.t_s[1], 0.005);
}

TEST(ReferenceCsv, ErrorsNameTheRowAndColumn) {
  const std::string head = "t,zmp_x,zmp_y,zmp_z,cog_z\n";
  const std::string ok = "0,0,0,0,0.2\n0.005,0,0,0,0.2\n";
  std::string e = errorOf("t,zmp_x,zmp_z,cog_z\n0,0,0,0.2\n");
  EXPECT_NE(e.find("missing column 'zmp_y'"), std::string::npos) << e;
  e = errorOf(head + ok + "0.011,0,0,0,0.2\n");
  EXPECT_NE(e.find("row 3"), std::string::npos) << e;
  EXPECT_NE(e.find("column 't'"), std::string::npos) << e;
  e = errorOf(head + ok + "0.01,0,nan,0,0.2\n");
  EXPECT_NE(e.find("row 3"), std::string::npos) << e;
  EXPECT_NE(e.find("column 'zmp_y'"), std::string::npos) << e;
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;
  e = errorOf(head + ok + "0.01,0,0,0.3,0.2\n");
  EXPECT_NE(e.find("column 'cog_z'"), std::string::npos) << e;
  EXPECT_NE(e.find("not above zmp_z"), std::string::npos) << e;
  e = errorOf(head + "0,0,0,0,0.2\n0.005,0,x1,0,0.2\n0.01,0,0,0,0.2\n");
  EXPECT_NE(e.find("row 2 (line 3), column 'zmp_y': 'x1' is not a number"), std::string::npos) << e;
  e = errorOf(head + ok + "0.01,0,0\n");
  EXPECT_NE(e.find("row 3"), std::string::npos) << e;
  EXPECT_NE(e.find("3 fields"), std::string::npos) << e;
  e = errorOf(std::string("\x89PNG\r\n\x1a\n\0\0\0", 11));
  EXPECT_NE(e.find("not a CSV"), std::string::npos) << e;
  e = errorOf("hello world\nthis is text\n");
  EXPECT_NE(e.find("missing column 't'"), std::string::npos) << e;
  e = errorOf(head + ok);
  EXPECT_NE(e.find("at least 3"), std::string::npos) << e;
  EXPECT_THROW(readReferenceCsv("/nonexistent/ref.csv", 0.005), ReferenceCsvError);
}
