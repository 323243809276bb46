// The one strict YAML reader (configs, world files, campaign.yaml): the text must be UTF-8,
// a mapping must not repeat a key, every key of a mapping must be consumed and every value must
// have the expected type; violations are InputError(file, line, "key: problem").
// Include only from .cc files (yaml-cpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <string>
#include <vector>

namespace rs {

// Parses YAML text; syntax errors, non-UTF-8 text and duplicate keys (anywhere in the
// document) are InputError(origin, line, ...).
YAML::Node LoadStrictYaml(const std::string& text, const std::string& origin);
// Reads and parses a file (InputError when it cannot be read or is a directory).
YAML::Node LoadStrictYamlFile(const std::string& path);

int LineOf(const YAML::Node& node);

// Converters for a single node; `key` is the dotted path used in messages.
double ToNumber(const YAML::Node& node, const std::string& origin, const std::string& key);
int ToInt(const YAML::Node& node, const std::string& origin, const std::string& key);
bool ToBool(const YAML::Node& node, const std::string& origin, const std::string& key);
std::string ToString(const YAML::Node& node, const std::string& origin, const std::string& key);
// A list of exactly `n` numbers (n = 0: any length >= 1).
std::vector<double> ToNumbers(const YAML::Node& node, const std::string& origin,
                              const std::string& key, size_t n);
Eigen::Vector2d ToVec2(const YAML::Node& node, const std::string& origin, const std::string& key);
// Throws unless `node` is a sequence (or null when allow_null).
void RequireSequence(const YAML::Node& node, const std::string& origin, const std::string& key);

class StrictMap {
 public:
  // `node` must be a mapping (or null / absent = empty mapping).
  StrictMap(const YAML::Node& node, const std::string& origin, const std::string& path);

  bool Has(const std::string& key) const;
  // Raw child (marked used); invalid node when absent.
  YAML::Node Child(const std::string& key);
  StrictMap Map(const std::string& key);

  double Number(const std::string& key, double fallback);
  // Positive / non-negative / probability checked variants.
  double Positive(const std::string& key, double fallback);
  double NonNegative(const std::string& key, double fallback);
  double Probability(const std::string& key, double fallback);
  int Int(const std::string& key, int fallback);
  std::string String(const std::string& key, const std::string& fallback);
  Eigen::Vector2d Vec2(const std::string& key);  // Required.

  // InputError at the key's line.
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;
  std::string Path(const std::string& key) const;
  const std::string& origin() const { return origin_; }
  int line() const { return LineOf(node_); }

  // Throws on the first key that was never read.
  void Finish() const;

 private:
  YAML::Node node_;
  std::string origin_;
  std::string path_;
  std::set<std::string> used_;
};

}  // namespace rs
