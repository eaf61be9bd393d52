#include "spatialcot/core/status.h"

#include <gtest/gtest.h>

namespace spatialcot {
namespace {

Result<int> Half(int x) {
  if (x % 2 != 0) return InvalidArgumentError(std::to_string(x) + " is odd");
  return x / 2;
}

Result<int> Quarter(int x) {
  SPATIALCOT_ASSIGN_OR_RETURN(const int h, Half(x));
  return Half(h);
}

TEST(StatusTest, OkAndErrors) {
  EXPECT_TRUE(Status::Ok().ok());
  const Status s = InfeasibleError("no room for the plate");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.ToString(), "infeasible: no room for the plate");
  EXPECT_EQ(s.WithContext("refine").message(), "refine: no room for the plate");
}

TEST(StatusTest, ResultPropagates) {
  EXPECT_EQ(*Quarter(8), 2);
  const auto r = Quarter(6);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "3 is odd");
  EXPECT_EQ(Quarter(5).value_or(-1), -1);
}

TEST(StatusDeathTest, ValueOfErrorAborts) {
  EXPECT_DEATH({ (void)Half(3).value(); }, "value\\(\\) of an error Result");
}

}  // namespace
}  // namespace spatialcot
