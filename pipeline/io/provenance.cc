#include "pipeline/io/provenance.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "pipeline/core/error.h"
#include "pipeline/core/sha256.h"

namespace rs {

const char* RadioslamVersion() { return "0.1.0"; }

std::string HashFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  Sha256 h;
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof(buffer));
    h.Update(buffer, static_cast<size_t>(in.gcount()));
  }
  return h.HexDigest();
}

Provenance MakeProvenance(const std::string& tool, const std::string& config_path,
                          const std::string& config_json, const std::vector<std::string>& inputs) {
  Provenance p;
  p.tool = tool;
  p.version = RadioslamVersion();
  p.config_path = config_path;
  p.config_json = config_json;
  for (const std::string& in : inputs) p.inputs.push_back({in, HashFile(in)});
  return p;
}

std::string ProvenanceToJson(const Provenance& p) {
  nlohmann::json j;
  j["tool"] = p.tool;
  j["version"] = p.version;
  j["config_path"] = p.config_path;
  j["config"] =
      p.config_json.empty() ? nlohmann::json::object() : nlohmann::json::parse(p.config_json);
  j["inputs"] = nlohmann::json::array();
  for (const InputHash& h : p.inputs)
    j["inputs"].push_back({{"path", h.path}, {"sha256", h.sha256}});
  for (const auto& kv : p.extra_json) j[kv.first] = nlohmann::json::parse(kv.second);
  return j.dump();
}

}  // namespace rs
