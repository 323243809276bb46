#include "pipeline/core/error.h"

#include <gtest/gtest.h>

#include "pipeline/core/types.h"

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

TEST(TechnologyOrThrow, NamesFileLineAndField) {
  EXPECT_EQ(TechnologyOrThrow("wifi", "f.json", 0, "technology"), Technology::kWifi);
  EXPECT_EQ(TechnologyOrThrow("lte", "f.json", 0, ""), Technology::kLte);
  for (const char* bad : {"WiFi", "fused", "", "lte "}) {
    try {
      TechnologyOrThrow(bad, "f.json", 3, "scans[2].technology");
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "f.json");
      EXPECT_EQ(e.line(), 3);
      EXPECT_EQ(std::string(e.what()),
                std::string("f.json:3: scans[2].technology: '") + bad + "' is not wifi or lte");
    }
  }
  try {
    TechnologyOrThrow("bt", "--technology", 0, "");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--technology: 'bt' is not wifi or lte");
  }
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
