// Replays every committed fuzz seed and crasher (tests/fuzz/corpus/<target>/*) through the
// reader entry points of the fuzz targets: each must succeed or throw InputError.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "tests/fuzz/fuzz_inputs.h"

namespace rs {
namespace {

TEST(FuzzRegression, EveryCommittedInputIsReadOrRejectedAsBadInput) {
  const std::map<std::string, std::function<void(const std::string&)>> targets = {
      {"fuzz_json", fuzz::Json},          {"fuzz_ply", fuzz::Ply},
      {"fuzz_carmen", fuzz::Carmen},      {"fuzz_ilc20", fuzz::Ilc20},
      {"fuzz_radio_csv", fuzz::RadioCsv}, {"fuzz_yaml", fuzz::Yaml}};
  const std::string root = std::string(RS_SOURCE_DIR) + "/tests/fuzz/corpus";
  for (const auto& [name, fn] : targets) {
    size_t inputs = 0;
    for (const auto& e : std::filesystem::directory_iterator(root + "/" + name)) {
      SCOPED_TRACE(e.path().string());
      std::ifstream in(e.path(), std::ios::binary);
      std::stringstream bytes;
      bytes << in.rdbuf();
      EXPECT_NO_THROW(fn(bytes.str()));
      ++inputs;
    }
    EXPECT_GE(inputs, 3u) << name << ": seeds missing";
  }
}

}  // namespace
}  // namespace rs
