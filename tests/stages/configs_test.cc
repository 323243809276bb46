// Every file in configs/ loads and passes Check() for every stage section, and
// configs/default.yaml documents every key of every stage with its default value.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pipeline/app/registry.h"
#include "pipeline/core/error.h"
#include "pipeline/io/strict_yaml.h"

namespace rs {
namespace {

const std::string kConfigs = std::string(RS_SOURCE_DIR) + "/configs";

TEST(Configs, EveryFileLoadsAndChecks) {
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(kConfigs)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    EXPECT_NO_THROW(ValidateConfigFile(entry.path().string())) << entry.path();
  }
  EXPECT_GE(files, 1);
}

// One key's effective value (rs-config --get, which the Makefile reads lidar_loops.chain_seed by).
TEST(Configs, EffectiveValueOfOneKey) {
  const std::string path = std::string(RS_BINARY_DIR) + "/get_test.yaml";
  std::ofstream(path) << "parse:\n  ilc20:\n    anchor: first_waypoint\n"
                         "radio_loops:\n  min_similarity: 0.85\n";
  EXPECT_EQ(EffectiveConfigValue(path, "parse.ilc20.anchor"), "first_waypoint");
  EXPECT_EQ(EffectiveConfigValue(path, "parse.ilc20.pdr.weinberg_k"), "0.38");  // Default.
  EXPECT_EQ(EffectiveConfigValue(path, "radio_loops.min_similarity"), "0.85");
  EXPECT_EQ(EffectiveConfigValue("", "radio_loops.min_similarity"), "0.9");
  EXPECT_EQ(EffectiveConfigValue("", "parse.lidar_stride"), "1");
#ifdef RS_WITH_LIDAR
  EXPECT_EQ(EffectiveConfigValue("", "lidar_loops.chain_seed"), "false");
#endif
  for (const char* bad :
       {"parse.ilc20", "parse.nope", "nope.key", "parse", "parse.ilc20..anchor"}) {
    EXPECT_THROW(EffectiveConfigValue(path, bad), InputError) << bad;
  }
}

// radio_loops.session_end_snap_s places the fingerprints on the odometry (the graph's nodes),
// radio_map.session_end_snap_s on the optimised trajectory: two stages, two sections, one
// meaning. Every config in configs/ gives them the same value (radio_map.h says why two keys).
TEST(Configs, SessionEndSnapAgreesBetweenRadioLoopsAndRadioMap) {
  for (const auto& entry : std::filesystem::recursive_directory_iterator(kConfigs)) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string p = entry.path().string();
    EXPECT_EQ(EffectiveConfigValue(p, "radio_loops.session_end_snap_s"),
              EffectiveConfigValue(p, "radio_map.session_end_snap_s"))
        << p;
  }
}

void CollectKeys(const YAML::Node& node, const std::string& prefix, std::vector<std::string>* out) {
  for (const auto& kv : node) {
    const std::string key = prefix + kv.first.as<std::string>();
    if (kv.second.IsMap()) {
      CollectKeys(kv.second, key + ".", out);
    } else {
      out->push_back(key);
    }
  }
}

TEST(Configs, DefaultYamlDocumentsEveryKeyWithItsDefault) {
  const std::string path = kConfigs + "/default.yaml";
  const YAML::Node root = LoadStrictYamlFile(path);  // The one strict reader: no duplicates.
  for (const SectionEntry& e : RegisteredSections()) {
    ASSERT_TRUE(root[e.section]) << "default.yaml lacks section " << e.section;
    std::vector<std::string> documented;
    CollectKeys(root[e.section], "", &documented);
    std::vector<std::string> keys = e.keys();
    std::sort(documented.begin(), documented.end());
    std::sort(keys.begin(), keys.end());
    EXPECT_EQ(documented, keys) << "section " << e.section;
    EXPECT_EQ(e.load(path), e.defaults()) << "section " << e.section << " differs from defaults";
  }
}

TEST(Configs, DefaultYamlIsTheGeneratedDocumentation) {
  std::ifstream in(kConfigs + "/default.yaml");
  std::stringstream text;
  text << in.rdbuf();
  // The file = a header comment + the generated body (regenerate with
  // `build/bin/rs-config --write-defaults configs/default.yaml`).
  const std::string body = DefaultConfigYaml();
  ASSERT_GE(text.str().size(), body.size());
  EXPECT_EQ(text.str().substr(text.str().size() - body.size()), body);
}

TEST(Configs, EveryKnownSectionIsRegistered) {
  std::vector<std::string> registered;
  for (const SectionEntry& e : RegisteredSections()) registered.push_back(e.section);
  for (const std::string& s : KnownConfigSections()) {
#ifndef RS_WITH_LIDAR
    if (s == "lidar_odometry" || s == "lidar_loops" || s == "rasterize") continue;
#endif
    EXPECT_NE(std::find(registered.begin(), registered.end(), s), registered.end()) << s;
  }
}

TEST(Configs, UnknownKeyInAnyRegisteredSectionIsRejected) {
  for (const SectionEntry& e : RegisteredSections()) {
    const std::string path = std::string(RS_BINARY_DIR) + "/bad_" + e.section + ".yaml";
    YAML::Emitter out;
    out << YAML::BeginMap << YAML::Key << e.section << YAML::Value << YAML::BeginMap << YAML::Key
        << "no_such_key" << YAML::Value << 1 << YAML::EndMap << YAML::EndMap;
    std::ofstream(path) << out.c_str();
    EXPECT_THROW(e.load(path), InputError) << e.section;
  }
}

}  // namespace
}  // namespace rs
