// Provenance recorded in every output: which tool made it, with which config and inputs.
// No wall-clock time is recorded, so the same inputs and config give identical bytes.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace rs {

struct InputHash {
  std::string path;
  std::string sha256;
};

struct Provenance {
  std::string tool;         // Executable name, e.g. "rs-train".
  std::string version;      // radioslam version.
  std::string config_path;  // Config file given (may be empty: defaults).
  std::string config_json;  // The stage's effective options, as JSON text.
  std::vector<InputHash> inputs;
  // Free-form notes as key and JSON text (e.g. "synthesized": "[\"odometry\"]").
  std::vector<std::pair<std::string, std::string>> extra_json;
};

// SHA-256 of a file's bytes; throws InputError when it cannot be read.
std::string HashFile(const std::string& path);

// Builds a provenance with hashes of every input path.
Provenance MakeProvenance(const std::string& tool, const std::string& config_path,
                          const std::string& config_json, const std::vector<std::string>& inputs);

// Provenance as a JSON object text.
std::string ProvenanceToJson(const Provenance& provenance);

const char* RadioslamVersion();

}  // namespace rs
