#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "insd/fixed_name.hpp"
#include "insd/records.hpp"

namespace insd {
namespace {

TEST(FixedName, WritingCutsTerminatesAndZeroFills) {
  char name[8];
  std::memset(name, 'x', sizeof name);
  copy_name(name, std::string("complementary"));
  EXPECT_STREQ(name, "complem");  // 7 characters and the terminator
  copy_name(name, "ekf");
  EXPECT_STREQ(name, "ekf");
  for (std::size_t i = 3; i < sizeof name; ++i) EXPECT_EQ(name[i], '\0') << i;  // no stale bytes
}

TEST(FixedName, ReadingStopsAtTheArrayEndWhenThereIsNoTerminator) {
  char full[4] = {'a', 'b', 'c', 'd'};  // a writer that used every byte
  EXPECT_EQ(name_view(full), "abcd");
  char shorter[6] = "ab";
  EXPECT_EQ(name_view(shorter), "ab");
}

TEST(FixedName, ARecordsNameCopiesWholeIntoABufferOneLonger) {
  NavState nav;
  std::memset(nav.estimator, 'e', sizeof nav.estimator);  // all kEstimatorNameLen bytes used
  char out[kEstimatorNameLen + 1];
  std::memset(out, 'x', sizeof out);
  copy_name(out, nav.estimator);
  EXPECT_EQ(std::string(out), std::string(kEstimatorNameLen, 'e'));  // terminated, nothing lost
}

}  // namespace
}  // namespace insd
