#include "pipeline/io/config.h"

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/io/parse.h"

namespace rs {
namespace {

struct Demo {
  double width = 0.05;
  int count = 3;
  bool flag = false;
  std::string name = "x";
  std::vector<double> pose = {0, 0, 0};
  double nested_gain = 1.0;
  void Visit(FieldVisitor& v) {
    v.Field("width", &width, "");
    v.Field("count", &count, "");
    v.Field("flag", &flag, "");
    v.Field("name", &name, "");
    v.Field("pose", &pose, "");
    v.BeginGroup("inner", "");
    v.Field("gain", &nested_gain, "");
    v.EndGroup();
  }
  void Check() const { Require(width > 0, "width", "must be > 0"); }
};

Demo Load(const std::string& yaml) {
  Demo d;
  LoadConfigSectionFromString(yaml, "test.yaml", "train", [&](FieldVisitor& v) { d.Visit(v); });
  return d;
}

std::string ErrorOf(const std::string& yaml) {
  try {
    Load(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, AppliesValuesAndKeepsDefaults) {
  const Demo d = Load("train:\n  width: 0.1\n  inner:\n    gain: 2.5\noptimize: {}\n");
  EXPECT_DOUBLE_EQ(d.width, 0.1);
  EXPECT_EQ(d.count, 3);
  EXPECT_DOUBLE_EQ(d.nested_gain, 2.5);
  EXPECT_DOUBLE_EQ(Load("").width, 0.05);
  EXPECT_DOUBLE_EQ(Load("optimize:\n  x: 1\n").width, 0.05);  // Section absent: defaults.
}

TEST(Config, RejectsUnknownKeysWithLine) {
  EXPECT_EQ(ErrorOf("train:\n  width: 0.1\n  widht: 0.2\n"),
            "test.yaml:3: unknown key 'train.widht'");
  EXPECT_EQ(ErrorOf("train:\n  inner:\n    gian: 1\n"),
            "test.yaml:3: unknown key 'train.inner.gian'");
  EXPECT_EQ(ErrorOf("trian:\n  width: 1\n"), "test.yaml:1: unknown section 'trian'");
}

TEST(Config, RejectsWrongTypes) {
  EXPECT_EQ(ErrorOf("train:\n  count: 2.5\n"), "test.yaml:2: train.count: expected an integer");
  EXPECT_EQ(ErrorOf("train:\n  flag: maybe\n"), "test.yaml:2: train.flag: expected true or false");
  EXPECT_EQ(ErrorOf("train:\n  pose: 3\n"), "test.yaml:2: train.pose: expected a list of numbers");
  EXPECT_NE(ErrorOf("train: [1, 2\n").find("YAML syntax"), std::string::npos);
}

TEST(Config, CheckFailureNamesDottedKey) {
  try {
    LoadOptions<ParseOptions>("", "parse");
  } catch (...) {
    FAIL() << "defaults must pass Check()";
  }
  ParseOptions p;
  p.lidar_stride = 0;
  EXPECT_THROW(p.Check(), OptionError);
}

TEST(Config, SerializesEffectiveOptions) {
  Demo d;
  const std::string json = FieldsToJson([&](FieldVisitor& v) { d.Visit(v); });
  EXPECT_NE(json.find("\"inner\":{\"gain\":1.0}"), std::string::npos) << json;
  const std::string yaml = FieldsToYaml([&](FieldVisitor& v) { d.Visit(v); });
  Demo back = Load("train:\n" + [&] {
    std::string indented;
    for (char c : "  " + yaml) {
      indented.push_back(c);
      if (c == '\n') indented += "  ";
    }
    return indented;
  }());
  EXPECT_DOUBLE_EQ(back.width, d.width);
}

}  // namespace
}  // namespace rs
