// Strict YAML configuration. A config file has one top-level section per stage
// (see configs/default.yaml). A stage reads its own section; an unknown top-level
// section, an unknown key, or a value of the wrong type is an InputError naming the
// file, line and dotted key.
#pragma once

#include <functional>
#include <string>

#include "pipeline/core/options.h"

namespace rs {

// The stage sections a config file may contain (listed once in io/config_sections.h).
const std::vector<std::string>& KnownConfigSections();

using VisitFn = std::function<void(FieldVisitor&)>;

// Applies `section` of the YAML file at `path` to the fields listed by `visit`.
// An empty path leaves the defaults. A missing section leaves the defaults.
void LoadConfigSection(const std::string& path, const std::string& section, const VisitFn& visit);

// Applies a YAML document given as text (for tests); `origin` names it in messages.
void LoadConfigSectionFromString(const std::string& yaml_text, const std::string& origin,
                                 const std::string& section, const VisitFn& visit);

// The text of a one-section config file holding `section` of the file at `path`
// (an empty section when the file has none).
std::string ExtractSectionYaml(const std::string& path, const std::string& section);

// Serializes the fields to JSON text (for provenance) and to YAML text (canonical form).
std::string FieldsToJson(const VisitFn& visit);
std::string FieldsToYaml(const VisitFn& visit);

// Rethrows a Check() failure as InputError naming the file and the dotted key.
[[noreturn]] void ThrowOptionError(const std::string& path, const std::string& section,
                                   const OptionError& e);

// Loads and checks a stage's options. Check() failures become InputError(path, ...).
template <class Options>
Options LoadOptions(const std::string& path, const std::string& section) {
  Options options;
  const VisitFn visit = [&](FieldVisitor& v) { options.Visit(v); };
  LoadConfigSection(path, section, visit);
  try {
    options.Check();
  } catch (const OptionError& e) {
    ThrowOptionError(path, section, e);
  }
  return options;
}

}  // namespace rs
