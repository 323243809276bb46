// Every stage's options, by config section: used to validate whole config files
// (rs-config --check, tests that load every file in configs/).
#pragma once

#include <string>
#include <vector>

#include "pipeline/io/config.h"

namespace rs {

struct SectionEntry {
  std::string section;
  // Loads the section of `path` into default options, checks them, and returns their JSON.
  std::string (*load)(const std::string& path);
  // The default options' JSON.
  std::string (*defaults)();
  // Dotted keys of every field (groups as "group.key").
  std::vector<std::string> (*keys)();
};

const std::vector<SectionEntry>& RegisteredSections();

// Loads and checks every registered section of a config file; throws InputError.
void ValidateConfigFile(const std::string& path);

}  // namespace rs
