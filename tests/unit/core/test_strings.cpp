#include <gtest/gtest.h>

#include "idem/core/strings.hpp"

using namespace idem;

TEST(Strings, EditDistanceCountsTranspositionAsOneEdit) {
  EXPECT_EQ(edit_distance("", ""), 0);
  EXPECT_EQ(edit_distance("end_time", "end_time"), 0);
  EXPECT_EQ(edit_distance("end_tmie", "end_time"), 1);  // adjacent transposition
  EXPECT_EQ(edit_distance("end_tme", "end_time"), 1);   // deletion
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3);
}

TEST(Strings, ClosestMatchSuggestsOnlyPlausibleTypos) {
  const std::vector<std::string> keys = {"end_time", "time_step", "output_interval"};
  EXPECT_EQ(closest_match("end_tme", keys), "end_time");
  EXPECT_EQ(closest_match("timestep", keys), "time_step");
  EXPECT_EQ(closest_match("output", keys), "output_interval");  // a prefix
  EXPECT_EQ(closest_match("gravity", keys), "");                // nothing close
  EXPECT_EQ(did_you_mean("end_tme", keys), "; did you mean 'end_time'?");
}

TEST(Strings, SplitJoinTrim) {
  EXPECT_EQ(split("a.b.c", '.'), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(split("a", '.'), (std::vector<std::string>{"a"}));
  EXPECT_EQ(join({"x", "y"}), "x, y");
  EXPECT_EQ(trim("  a b \n"), "a b");
}

TEST(Strings, Durations) {
  EXPECT_EQ(format_duration(12.34), "12.3 s");
  EXPECT_EQ(format_duration(125), "2:05");
  EXPECT_EQ(format_duration(3725), "1:02:05");
}
