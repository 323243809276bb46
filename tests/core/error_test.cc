#include "pipeline/core/error.h"

#include <gtest/gtest.h>

namespace rs {
namespace {

TEST(ParseDouble, AcceptsOnlyWholeFiniteNumbers) {
  double v = 0;
  EXPECT_TRUE(ParseDouble("-63.5", &v));
  EXPECT_DOUBLE_EQ(v, -63.5);
  EXPECT_TRUE(ParseDouble("1e3", &v));
  EXPECT_FALSE(ParseDouble("", &v));
  EXPECT_FALSE(ParseDouble("12x", &v));
  EXPECT_FALSE(ParseDouble("nan", &v));
  EXPECT_FALSE(ParseDouble("inf", &v));
  EXPECT_FALSE(ParseDouble(" 1", &v));
}

TEST(ParseInt, RejectsFractions) {
  long long v = 0;
  EXPECT_TRUE(ParseInt("-12", &v));
  EXPECT_EQ(v, -12);
  EXPECT_FALSE(ParseInt("1.5", &v));
  EXPECT_FALSE(ParseInt("99999999999999999999", &v));
}

TEST(Split, KeepsEmptyCsvFieldsAndDropsWhitespaceRuns) {
  EXPECT_EQ(SplitFields("a,,b", ',').size(), 3u);
  EXPECT_EQ(SplitFields("a,b\r", ',')[1], "b");
  EXPECT_EQ(SplitWhitespace("  a \t b  ").size(), 2u);
}

TEST(InputError, NamesFileAndLine) {
  EXPECT_STREQ(InputError("wifi.csv", 12, "bad").what(), "wifi.csv:12: bad");
  EXPECT_STREQ(InputError("cfg.yaml", 0, "bad").what(), "cfg.yaml: bad");
}

}  // namespace
}  // namespace rs
