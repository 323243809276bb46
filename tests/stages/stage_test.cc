// Command-line handling shared by the stages (pipeline/app/stage.h).
#include "pipeline/app/stage.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace rs {
namespace {

// Runs RunStage on `argv` (after the tool name); `body` sees the parsed arguments.
int RunArgs(const StageSpec& spec, std::vector<std::string> argv,
            const std::function<void(const Args&)>& body) {
  argv.insert(argv.begin(), spec.tool);
  std::vector<char*> ptrs;
  for (std::string& a : argv) ptrs.push_back(a.data());
  return RunStage(spec, static_cast<int>(ptrs.size()), ptrs.data(), body);
}

const StageSpec kSpec{"rs-test",
                      "test stage",
                      "",
                      {{"odometry", "odometry JSON"},
                       {"constraints", "constraints JSON", false, false, true},
                       {"compare", "NAME=trajectory.json to compare with", false, false, true},
                       TechnologyFlag(),
                       ValueFlag("mode", "MODE", "a word, not a file"),
                       {"out", "output", true, true}}};

TEST(StageInputFiles, ListsInputFilesNotValuesNorOutputs) {
  std::vector<std::string> files;
  const int rc = RunArgs(
      kSpec,
      {"--odometry", "odo.json", "--technology", "wifi", "--constraints", "a.json", "--mode",
       "fast", "--compare", "radio=traj.json", "--constraints", "b.json", "--out", "o.json"},
      [&](const Args& args) { files = StageInputFiles(kSpec, args); });
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(files, (std::vector<std::string>{"odo.json", "a.json", "b.json", "traj.json"}));
}

TEST(StageInputFiles, ValueFlagsAreDeclaredNotGuessedByName) {
  // A flag named like a value flag but declared a file is an input; a declared value is not.
  const StageSpec spec{"rs-test",
                       "test stage",
                       "",
                       {{"section", "a file that happens to be called section"},
                        ValueFlag("layout", "LAYOUT", "a layout name", true)}};
  std::vector<std::string> files;
  EXPECT_EQ(RunArgs(spec, {"--section", "s.yaml", "--layout", "grid"},
                    [&](const Args& args) { files = StageInputFiles(spec, args); }),
            0);
  EXPECT_EQ(files, std::vector<std::string>{"s.yaml"});
  // A required value flag is still required.
  EXPECT_EQ(RunArgs(spec, {"--section", "s.yaml"}, [](const Args&) {}), 2);
}

TEST(TechnologyFlag, RequiredAndChecked) {
  EXPECT_EQ(RunArgs(kSpec, {"--odometry", "o", "--out", "x"}, [](const Args&) {}), 2);
  EXPECT_EQ(RunArgs(kSpec, {"--odometry", "o", "--out", "x", "--technology", "radar"},
                    [](const Args& args) { GetTechnology(args); }),
            2);
  Technology tech = Technology::kWifi;
  EXPECT_EQ(RunArgs(kSpec, {"--odometry", "o", "--out", "x", "--technology", "lte"},
                    [&](const Args& args) { tech = GetTechnology(args); }),
            0);
  EXPECT_EQ(tech, Technology::kLte);
}

}  // namespace
}  // namespace rs
