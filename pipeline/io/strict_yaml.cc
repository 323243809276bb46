#include "pipeline/io/strict_yaml.h"

#include <cmath>
#include <set>

#include "pipeline/core/error.h"
#include "pipeline/io/atomic_file.h"

namespace rs {

namespace {

// Throws on the first mapping that repeats a key (yaml-cpp keeps both, lookups the first).
void CheckNoDuplicateKeys(const YAML::Node& node, const std::string& origin) {
  if (node.IsSequence()) {
    for (const YAML::Node& child : node) CheckNoDuplicateKeys(child, origin);
  } else if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
      if (!kv.first.IsScalar()) {
        throw InputError(origin, LineOf(kv.first), "a mapping key must be a plain value");
      }
      if (!seen.insert(key).second) {
        throw InputError(origin, LineOf(kv.first), "key '" + key + "' appears twice");
      }
      CheckNoDuplicateKeys(kv.second, origin);
    }
  }
}

}  // namespace

YAML::Node LoadStrictYaml(const std::string& text, const std::string& origin) {
  int line_no = 1;
  for (size_t start = 0; start <= text.size(); ++line_no) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    CheckUtf8(text.substr(start, end - start), origin, line_no);
    start = end + 1;
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(origin, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax: " + e.msg);
  }
  CheckNoDuplicateKeys(root, origin);
  return root;
}

YAML::Node LoadStrictYamlFile(const std::string& path) {
  return LoadStrictYaml(ReadFileToString(path), path);
}

int LineOf(const YAML::Node& node) {
  return node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
}

double ToNumber(const YAML::Node& node, const std::string& origin, const std::string& key) {
  double v = 0.0;
  if (!node.IsScalar() || !ParseDouble(node.Scalar(), &v)) {
    throw InputError(origin, LineOf(node), key + ": expected a number");
  }
  return v;
}

int ToInt(const YAML::Node& node, const std::string& origin, const std::string& key) {
  long long v = 0;
  if (!node.IsScalar() || !ParseInt(node.Scalar(), &v) || v < -2147483647LL || v > 2147483647LL) {
    throw InputError(origin, LineOf(node), key + ": expected an integer");
  }
  return static_cast<int>(v);
}

bool ToBool(const YAML::Node& node, const std::string& origin, const std::string& key) {
  if (node.IsScalar()) {
    const std::string& v = node.Scalar();
    if (v == "true" || v == "True" || v == "TRUE") return true;
    if (v == "false" || v == "False" || v == "FALSE") return false;
  }
  throw InputError(origin, LineOf(node), key + ": expected true or false");
}

std::string ToString(const YAML::Node& node, const std::string& origin, const std::string& key) {
  if (!node.IsScalar()) throw InputError(origin, LineOf(node), key + ": expected a string");
  return node.Scalar();
}

void RequireSequence(const YAML::Node& node, const std::string& origin, const std::string& key) {
  if (!node.IsSequence()) throw InputError(origin, LineOf(node), key + ": expected a list");
}

std::vector<double> ToNumbers(const YAML::Node& node, const std::string& origin,
                              const std::string& key, size_t n) {
  RequireSequence(node, origin, key);
  if ((n > 0 && node.size() != n) || (n == 0 && node.size() == 0)) {
    throw InputError(origin, LineOf(node),
                     key + ": expected a list of " +
                         (n > 0 ? std::to_string(n) : std::string("at least 1")) + " numbers");
  }
  std::vector<double> out;
  for (size_t k = 0; k < node.size(); ++k) {
    out.push_back(ToNumber(node[k], origin, key + "[" + std::to_string(k) + "]"));
  }
  return out;
}

Eigen::Vector2d ToVec2(const YAML::Node& node, const std::string& origin, const std::string& key) {
  const std::vector<double> v = ToNumbers(node, origin, key, 2);
  return Eigen::Vector2d(v[0], v[1]);
}

StrictMap::StrictMap(const YAML::Node& node, const std::string& origin, const std::string& path)
    : node_(node), origin_(origin), path_(path) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw InputError(origin_, LineOf(node_),
                     (path_.empty() ? "document" : path_) + ": expected a mapping");
  }
}

std::string StrictMap::Path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool StrictMap::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node StrictMap::Child(const std::string& key) {
  used_.insert(key);
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  return node_[key];
}

StrictMap StrictMap::Map(const std::string& key) {
  return StrictMap(Child(key), origin_, Path(key));
}

void StrictMap::Fail(const std::string& key, const std::string& what) const {
  const int line = node_.IsMap() && node_[key].IsDefined() ? LineOf(node_[key]) : LineOf(node_);
  throw InputError(origin_, line, Path(key) + ": " + what);
}

double StrictMap::Number(const std::string& key, double fallback) {
  if (!Has(key)) {
    used_.insert(key);
    return fallback;
  }
  return ToNumber(Child(key), origin_, Path(key));
}

double StrictMap::Positive(const std::string& key, double fallback) {
  const double v = Number(key, fallback);
  if (!(v > 0.0)) Fail(key, "must be > 0");
  return v;
}

double StrictMap::NonNegative(const std::string& key, double fallback) {
  const double v = Number(key, fallback);
  if (!(v >= 0.0)) Fail(key, "must be >= 0");
  return v;
}

double StrictMap::Probability(const std::string& key, double fallback) {
  const double v = Number(key, fallback);
  if (!(v >= 0.0 && v <= 1.0)) Fail(key, "must be in [0, 1]");
  return v;
}

int StrictMap::Int(const std::string& key, int fallback) {
  if (!Has(key)) {
    used_.insert(key);
    return fallback;
  }
  return ToInt(Child(key), origin_, Path(key));
}

std::string StrictMap::String(const std::string& key, const std::string& fallback) {
  if (!Has(key)) {
    used_.insert(key);
    return fallback;
  }
  return ToString(Child(key), origin_, Path(key));
}

Eigen::Vector2d StrictMap::Vec2(const std::string& key) {
  if (!Has(key)) Fail(key, "missing (expected [x, y])");
  return ToVec2(Child(key), origin_, Path(key));
}

void StrictMap::Finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    if (!used_.count(k)) {
      throw InputError(origin_, LineOf(kv.first), "unknown key '" + Path(k) + "'");
    }
  }
}

}  // namespace rs
