#include "pipeline/app/registry.h"

#include "pipeline/io/parse.h"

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

template <class Options, const char* kSection>
SectionEntry Make() {
  return {kSection, &Load<Options, kSection>, &Defaults<Options>, &Keys<Options>};
}

constexpr char kParse[] = "parse";

}  // namespace

const std::vector<SectionEntry>& RegisteredSections() {
  static const std::vector<SectionEntry> kEntries = {
      Make<ParseOptions, kParse>(),
  };
  return kEntries;
}

void ValidateConfigFile(const std::string& path) {
  LoadConfigSection(path, "", [](FieldVisitor&) {});  // Sections and syntax.
  for (const SectionEntry& e : RegisteredSections()) e.load(path);
}

}  // namespace rs
