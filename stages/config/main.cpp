// rs-config: extracts one stage's section of a config file, for make. The output is
// rewritten only when its content changes, so editing one section re-runs only the
// stages downstream of it.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "pipeline/app/stage.h"
#include "pipeline/core/error.h"
#include "pipeline/io/atomic_file.h"

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-config",
      "Writes section --section of --in as a one-section config file to --out, touching\n"
      "--out only when its content changes. Unknown sections are an error.",
      "",
      {{"in", "config file (YAML, sections per stage)"},
       {"section", "section to extract, e.g. train"},
       {"out", "one-section config file", true, true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    const std::string in = args.Get("in"), section = args.Get("section");
    const auto& known = rs::KnownConfigSections();
    if (std::find(known.begin(), known.end(), section) == known.end()) {
      throw rs::InputError(in, 0, "--section '" + section + "' is not a stage section");
    }
    // Validates the top level (sections) and syntax; stages validate their keys.
    rs::LoadConfigSection(in, "", [](rs::FieldVisitor&) {});
    YAML::Node root = YAML::Load(rs::ReadFileToString(in));
    YAML::Emitter out;
    out << YAML::BeginMap << YAML::Key << section << YAML::Value
        << (root && root.IsMap() && root[section] ? root[section] : YAML::Node(YAML::NodeType::Map))
        << YAML::EndMap;
    const std::string text = std::string(out.c_str()) + "\n";
    std::ifstream existing(args.Get("out"));
    std::stringstream current;
    current << existing.rdbuf();
    if (!existing || current.str() != text) rs::WriteTextAtomically(args.Get("out"), text);
  });
}
