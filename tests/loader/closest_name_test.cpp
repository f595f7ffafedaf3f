#include "insd/loader/closest_name.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

using insd::loader::closest_name;
using insd::loader::edit_distance;

TEST(EditDistance, CountsInsertionsDeletionsAndSubstitutions) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("rate_hz", "rate_hz"), 0u);
  EXPECT_EQ(edit_distance("rate_hz", "rat_hz"), 1u);
  EXPECT_EQ(edit_distance("rate_hz", "rate_Hz"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
}

TEST(ClosestName, SuggestsThePlausibleTypo) {
  const std::vector<std::string> keys{"rate_hz", "device", "chip"};
  EXPECT_EQ(closest_name("rate_hzz", keys), "rate_hz");
  EXPECT_EQ(closest_name("devcie", keys), "device");
}

TEST(ClosestName, SuggestsNothingForAnUnrelatedWord) {
  const std::vector<std::string> keys{"rate_hz", "device", "chip"};
  EXPECT_EQ(closest_name("temperature", keys), std::nullopt);
}
