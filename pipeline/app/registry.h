// Every stage's options, by config section: used to validate whole config files
// (rs-config --check, tests that load every file in configs/).
#pragma once

#include <string>
#include <vector>

#include "pipeline/io/config.h"

namespace rs {

struct SectionEntry {
  std::string section;
  std::string summary;  // Which stage reads the section.
  // Loads the section of `path` into default options, checks them, and returns their JSON.
  std::string (*load)(const std::string& path);
  // The default options' JSON.
  std::string (*defaults)();
  // Dotted keys of every field (groups as "group.key").
  std::vector<std::string> (*keys)();
  // The default options as YAML lines (indented by 2), each key below its doc comment.
  std::string (*doc_yaml)();
};

const std::vector<SectionEntry>& RegisteredSections();

// Loads and checks every registered section of a config file; throws InputError.
void ValidateConfigFile(const std::string& path);

// The effective value of one key ("section.key", groups dotted: "parse.ilc20.anchor") in the
// config file at `path` ("" = the defaults): the section loaded and checked as its stage loads
// it, the value as text (true / false, a number as JSON writes it, a string as is, a list as
// JSON). InputError naming "--get" for an unknown section or key, or a group.
std::string EffectiveConfigValue(const std::string& path, const std::string& dotted_key);

// Every registered section with its defaults and doc comments: the body of
// configs/default.yaml (after its header comment).
std::string DefaultConfigYaml();

}  // namespace rs
