#include "pipeline/io/config.h"

#include "pipeline/io/config_sections.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/io/atomic_file.h"
#include "pipeline/io/strict_yaml.h"

namespace rs {
namespace {

// Applies YAML values to fields, remembering which keys were used.
class YamlReader : public FieldVisitor {
 public:
  YamlReader(const std::string& origin, const std::string& section, const YAML::Node& node)
      : origin_(origin) {
    stack_.push_back({section, node, {}});
  }

  void Field(const char* key, double* value, const char* /*doc*/) override {
    Read(key, [&](const YAML::Node& n, const std::string& k) { *value = ToNumber(n, origin_, k); });
  }
  void Field(const char* key, int* value, const char* /*doc*/) override {
    Read(key, [&](const YAML::Node& n, const std::string& k) { *value = ToInt(n, origin_, k); });
  }
  void Field(const char* key, bool* value, const char* /*doc*/) override {
    Read(key, [&](const YAML::Node& n, const std::string& k) { *value = ToBool(n, origin_, k); });
  }
  void Field(const char* key, std::string* value, const char* /*doc*/) override {
    Read(key, [&](const YAML::Node& n, const std::string& k) { *value = ToString(n, origin_, k); });
  }
  void Field(const char* key, std::vector<double>* value, const char* /*doc*/) override {
    Read(key, [&](const YAML::Node& n, const std::string& k) {
      if (!n.IsSequence()) throw InputError(origin_, LineOf(n), k + ": expected a list of numbers");
      value->clear();
      for (size_t i = 0; i < n.size(); ++i) {
        value->push_back(ToNumber(n[i], origin_, k + "[" + std::to_string(i) + "]"));
      }
    });
  }
  void Field(const char* key, std::vector<std::string>* value, const char* /*doc*/) override {
    Read(key, [&](const YAML::Node& n, const std::string& k) {
      if (!n.IsSequence()) throw InputError(origin_, LineOf(n), k + ": expected a list of strings");
      value->clear();
      for (size_t i = 0; i < n.size(); ++i) {
        value->push_back(ToString(n[i], origin_, k + "[" + std::to_string(i) + "]"));
      }
    });
  }
  void BeginGroup(const char* key, const char* /*doc*/) override {
    Frame& top = stack_.back();
    Use(&top, key);
    YAML::Node child;
    const YAML::Node& parent = top.node;
    if (parent && parent.IsMap() && parent[key]) {
      child = parent[key];
      if (!child.IsMap() && !child.IsNull()) {
        throw InputError(origin_, LineOf(child), Path(key) + ": expected a mapping");
      }
    }
    stack_.push_back({Path(key), child, {}});
  }
  void EndGroup() override {
    CheckUnused(stack_.back());
    stack_.pop_back();
  }
  void Finish() { CheckUnused(stack_.back()); }

 private:
  struct Frame {
    std::string path;
    YAML::Node node;
    std::set<std::string> used;
  };

  std::string Path(const std::string& key) const { return stack_.back().path + "." + key; }

  // An options struct that lists a key twice is a programming error, caught by any load.
  void Use(Frame* frame, const char* key) const {
    if (!frame->used.insert(key).second) {
      throw std::logic_error("option '" + frame->path + "." + key + "' is registered twice");
    }
  }

  template <class Fn>
  void Read(const char* key, Fn fn) {
    Frame& top = stack_.back();
    Use(&top, key);
    const YAML::Node& parent = top.node;
    if (!parent || !parent.IsMap()) return;
    const YAML::Node n = parent[key];
    if (!n) return;
    fn(n, Path(key));
  }

  void CheckUnused(const Frame& frame) const {
    if (!frame.node || !frame.node.IsMap()) return;
    for (const auto& kv : frame.node) {
      const std::string k = kv.first.Scalar();
      if (!frame.used.count(k)) {
        throw InputError(origin_, LineOf(kv.first), "unknown key '" + frame.path + "." + k + "'");
      }
    }
  }

  std::string origin_;
  std::vector<Frame> stack_;
};

// Writes fields into a JSON object.
class JsonWriter : public FieldVisitor {
 public:
  JsonWriter() { stack_.push_back(nlohmann::json::object()); }
  void Field(const char* key, double* v, const char*) override { stack_.back()[key] = *v; }
  void Field(const char* key, int* v, const char*) override { stack_.back()[key] = *v; }
  void Field(const char* key, bool* v, const char*) override { stack_.back()[key] = *v; }
  void Field(const char* key, std::string* v, const char*) override { stack_.back()[key] = *v; }
  void Field(const char* key, std::vector<double>* v, const char*) override {
    stack_.back()[key] = *v;
  }
  void Field(const char* key, std::vector<std::string>* v, const char*) override {
    stack_.back()[key] = *v;
  }
  void BeginGroup(const char* key, const char*) override {
    keys_.push_back(key);
    stack_.push_back(nlohmann::json::object());
  }
  void EndGroup() override {
    nlohmann::json child = std::move(stack_.back());
    stack_.pop_back();
    stack_.back()[keys_.back()] = std::move(child);
    keys_.pop_back();
  }
  const nlohmann::json& result() const { return stack_.front(); }

 private:
  std::vector<nlohmann::json> stack_;
  std::vector<std::string> keys_;
};

void ApplyDocument(const YAML::Node& root, const std::string& origin, const std::string& section,
                   const VisitFn& visit) {
  if (root && !root.IsNull() && !root.IsMap()) {
    throw InputError(origin, LineOf(root), "expected a mapping of stage sections");
  }
  YAML::Node node;
  if (root && root.IsMap()) {
    const auto& known = KnownConfigSections();
    for (const auto& kv : root) {
      const std::string k = kv.first.Scalar();
      if (std::find(known.begin(), known.end(), k) == known.end()) {
        throw InputError(origin, LineOf(kv.first), "unknown section '" + k + "'");
      }
    }
    const YAML::Node& const_root = root;  // const lookup: no zombie node for a missing key.
    if (const_root[section]) node = const_root[section];
    if (node && !node.IsMap() && !node.IsNull()) {
      throw InputError(origin, LineOf(node), section + ": expected a mapping");
    }
  }
  YamlReader reader(origin, section, node);
  visit(reader);
  reader.Finish();
}

}  // namespace

const std::vector<std::string>& KnownConfigSections() {
#define RS_SECTION_NAME(name, type, summary) #name,
  static const std::vector<std::string> kSections = {
      RS_CONFIG_SECTIONS(RS_SECTION_NAME, RS_SECTION_NAME)};
#undef RS_SECTION_NAME
  return kSections;
}

void LoadConfigSection(const std::string& path, const std::string& section, const VisitFn& visit) {
  if (path.empty()) {
    YamlReader reader("<defaults>", section, YAML::Node());
    visit(reader);
    return;
  }
  LoadConfigSectionFromString(ReadFileToString(path), path, section, visit);
}

void LoadConfigSectionFromString(const std::string& yaml_text, const std::string& origin,
                                 const std::string& section, const VisitFn& visit) {
  ApplyDocument(LoadStrictYaml(yaml_text, origin), origin, section, visit);
}

void ThrowOptionError(const std::string& path, const std::string& section, const OptionError& e) {
  throw InputError(path.empty() ? "<defaults>" : path, 0,
                   section + "." + e.key() + ": " + e.message());
}

std::string ExtractSectionYaml(const std::string& path, const std::string& section) {
  const auto& known = KnownConfigSections();
  if (std::find(known.begin(), known.end(), section) == known.end()) {
    throw InputError(path, 0, "'" + section + "' is not a stage section");
  }
  const std::string text = ReadFileToString(path);
  LoadConfigSectionFromString(text, path, "", [](FieldVisitor&) {});  // Syntax, sections.
  const YAML::Node root = LoadStrictYaml(text, path);
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << section << YAML::Value
      << (root.IsMap() && root[section] ? root[section] : YAML::Node(YAML::NodeType::Map))
      << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string FieldsToJson(const VisitFn& visit) {
  JsonWriter writer;
  visit(writer);
  return writer.result().dump();
}

std::string FieldsToYaml(const VisitFn& visit) {
  JsonWriter writer;
  visit(writer);
  YAML::Node node = YAML::Load(writer.result().dump());
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

}  // namespace rs
