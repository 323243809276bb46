// Options reflection. Each stage's options struct lists its fields once, in
//   void Visit(FieldVisitor& v);
// and the same list drives strict YAML loading, provenance JSON and the documentation
// check of configs/default.yaml. Check() validates values and throws OptionError.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace rs {

// An invalid option value; `key` is the dotted path below the stage section.
class OptionError : public std::invalid_argument {
 public:
  OptionError(const std::string& key, const std::string& message)
      : std::invalid_argument(key + ": " + message), key_(key), message_(message) {}
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }  // what() without the key.

 private:
  std::string key_, message_;
};

class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;
  virtual void Field(const char* key, double* value, const char* doc) = 0;
  virtual void Field(const char* key, int* value, const char* doc) = 0;
  virtual void Field(const char* key, bool* value, const char* doc) = 0;
  virtual void Field(const char* key, std::string* value, const char* doc) = 0;
  virtual void Field(const char* key, std::vector<double>* value, const char* doc) = 0;
  virtual void Field(const char* key, std::vector<std::string>* value, const char* doc) = 0;
  // Nested group of fields: BeginGroup, fields, EndGroup.
  virtual void BeginGroup(const char* key, const char* doc) = 0;
  virtual void EndGroup() = 0;
};

// Visits a nested options struct as the group `key`.
template <class Group>
void VisitGroup(FieldVisitor& v, const char* key, const char* doc, Group* group) {
  v.BeginGroup(key, doc);
  group->Visit(v);
  v.EndGroup();
}

// Runs a nested group's Check(), prefixing the key of its OptionError with `key`.
template <class Group>
void CheckGroup(const char* key, const Group& group) {
  try {
    group.Check();
  } catch (const OptionError& e) {
    throw OptionError(std::string(key) + "." + e.key(), e.message());
  }
}

// Throws OptionError(key, what) unless `ok`.
inline void Require(bool ok, const char* key, const char* what) {
  if (!ok) throw OptionError(key, what);
}

}  // namespace rs
