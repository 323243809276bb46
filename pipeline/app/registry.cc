#include "pipeline/app/registry.h"

#include <charconv>

#include "pipeline/core/error.h"
#include "pipeline/eval/evaluate.h"
#include "pipeline/eval/outliers.h"
#include "pipeline/graph/optimize.h"
#include "pipeline/io/config_sections.h"
#include "pipeline/io/json_util.h"
#include "pipeline/pdr/ilc_campaign.h"
#include "pipeline/radio/loops.h"
#include "pipeline/radio/model.h"
#include "pipeline/radio/radio_map.h"
#include "pipeline/sim/simulate.h"
#include "pipeline/sim/synthesize.h"
#ifdef RS_WITH_LIDAR
#include "pipeline/lidar/lidar_loops.h"
#include "pipeline/lidar/lidar_odometry.h"
#include "pipeline/map/rasterize.h"
#endif

namespace rs {
namespace {

// Collects dotted field names.
class KeyCollector : public FieldVisitor {
 public:
  void Field(const char* k, double*, const char*) override { Add(k); }
  void Field(const char* k, int*, const char*) override { Add(k); }
  void Field(const char* k, bool*, const char*) override { Add(k); }
  void Field(const char* k, std::string*, const char*) override { Add(k); }
  void Field(const char* k, std::vector<double>*, const char*) override { Add(k); }
  void Field(const char* k, std::vector<std::string>*, const char*) override { Add(k); }
  void BeginGroup(const char* k, const char*) override { prefix_.push_back(k); }
  void EndGroup() override { prefix_.pop_back(); }
  std::vector<std::string> keys;

 private:
  void Add(const char* k) {
    std::string full;
    for (const std::string& p : prefix_) full += p + ".";
    keys.push_back(full + k);
  }
  std::vector<std::string> prefix_;
};

// Writes fields as commented YAML: the doc string above each key.
class DocWriter : public FieldVisitor {
 public:
  explicit DocWriter(int indent) : indent_(indent) {}
  void Field(const char* k, double* v, const char* doc) override { Emit(k, Number(*v), doc); }
  void Field(const char* k, int* v, const char* doc) override { Emit(k, std::to_string(*v), doc); }
  void Field(const char* k, bool* v, const char* doc) override {
    Emit(k, *v ? "true" : "false", doc);
  }
  void Field(const char* k, std::string* v, const char* doc) override { Emit(k, Quote(*v), doc); }
  void Field(const char* k, std::vector<double>* v, const char* doc) override {
    std::string s = "[";
    for (size_t i = 0; i < v->size(); ++i) s += (i ? ", " : "") + Number((*v)[i]);
    Emit(k, s + "]", doc);
  }
  void Field(const char* k, std::vector<std::string>* v, const char* doc) override {
    std::string s = "[";
    for (size_t i = 0; i < v->size(); ++i) s += (i ? ", " : "") + Quote((*v)[i]);
    Emit(k, s + "]", doc);
  }
  void BeginGroup(const char* k, const char* doc) override {
    Emit(k, "", doc);
    indent_ += 2;
  }
  void EndGroup() override { indent_ -= 2; }
  std::string text;

 private:
  static std::string Number(double v) {
    char buffer[64];
    auto r = std::to_chars(buffer, buffer + sizeof(buffer), v);
    std::string s(buffer, r.ptr);
    // YAML reads "1e-06" as a string; give exponents a mantissa dot.
    const size_t e = s.find('e');
    if (e != std::string::npos && s.find('.') == std::string::npos) s.insert(e, ".0");
    return s;
  }
  static std::string Quote(const std::string& s) {
    const bool plain = !s.empty() && s.find_first_of(":#{}[],&*!|>'\"%@`") == std::string::npos &&
                       s != "true" && s != "false" && s != "null" && s.front() != ' ' &&
                       s.front() != '-' && s.back() != ' ';
    return plain ? s : "\"" + s + "\"";
  }
  void Emit(const char* key, const std::string& value, const char* doc) {
    const std::string pad(indent_, ' ');
    if (doc && *doc) text += pad + "# " + doc + "\n";
    text += pad + key + ":" + (value.empty() ? "" : " " + value) + "\n";
  }
  int indent_;
};

template <class Options, const char* kSection>
std::string Load(const std::string& path) {
  Options o = LoadOptions<Options>(path, kSection);
  return FieldsToJson([&](FieldVisitor& v) { o.Visit(v); });
}
template <class Options>
std::string Defaults() {
  Options o;
  return FieldsToJson([&](FieldVisitor& v) { o.Visit(v); });
}
template <class Options>
std::vector<std::string> Keys() {
  Options o;
  KeyCollector c;
  o.Visit(c);
  return c.keys;
}
template <class Options>
std::string DocYaml() {
  Options o;
  DocWriter w(2);
  o.Visit(w);
  return w.text;
}

template <class Options, const char* kSection>
SectionEntry Make(const char* summary) {
  return {kSection,           summary,        &Load<Options, kSection>,
          &Defaults<Options>, &Keys<Options>, &DocYaml<Options>};
}

// One name constant per section (a template argument needs linkage).
#define RS_SECTION_CONSTANT(name, type, summary) constexpr char k_##name[] = #name;
RS_CONFIG_SECTIONS(RS_SECTION_CONSTANT, RS_SECTION_CONSTANT)
#undef RS_SECTION_CONSTANT

}  // namespace

const std::vector<SectionEntry>& RegisteredSections() {
#define RS_SECTION_ENTRY(name, type, summary) Make<type, k_##name>(summary),
#ifdef RS_WITH_LIDAR
#define RS_LIDAR_SECTION_ENTRY RS_SECTION_ENTRY
#else
#define RS_LIDAR_SECTION_ENTRY(name, type, summary)
#endif
  static const std::vector<SectionEntry> kEntries = {
      RS_CONFIG_SECTIONS(RS_SECTION_ENTRY, RS_LIDAR_SECTION_ENTRY)};
#undef RS_SECTION_ENTRY
#undef RS_LIDAR_SECTION_ENTRY
  return kEntries;
}

void ValidateConfigFile(const std::string& path) {
  LoadConfigSection(path, "", [](FieldVisitor&) {});  // Sections and syntax.
  for (const SectionEntry& e : RegisteredSections()) e.load(path);
}

std::string EffectiveConfigValue(const std::string& path, const std::string& dotted_key) {
  const size_t dot = dotted_key.find('.');
  const std::string section = dotted_key.substr(0, dot);
  for (const SectionEntry& e : RegisteredSections()) {
    if (e.section != section || dot == std::string::npos) continue;
    Json value = Json::parse(path.empty() ? e.defaults() : e.load(path));
    for (const std::string& key : SplitFields(dotted_key.substr(dot + 1), '.')) {
      if (!value.is_object() || !value.contains(key)) value = Json();
      if (value.is_null()) break;
      value = Json(value.at(key));
    }
    if (value.is_null() || value.is_object()) break;
    return value.is_string() ? value.get<std::string>() : value.dump();
  }
  throw InputError("--get", 0, "'" + dotted_key + "' is no key of a registered section");
}

std::string DefaultConfigYaml() {
  std::string out;
  for (const SectionEntry& e : RegisteredSections()) {
    out += "\n# " + e.summary + "\n" + e.section + ":\n" + e.doc_yaml();
  }
  return out;
}

}  // namespace rs
