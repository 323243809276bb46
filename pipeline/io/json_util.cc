#include "pipeline/io/json_util.h"

#include <algorithm>
#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/io/atomic_file.h"

namespace rs {

Json ReadJsonFile(const std::string& path) { return ReadJsonFile(path, nullptr); }

Json ReadJsonFile(const std::string& path, const Json::parser_callback_t& callback) {
  const std::string text = ReadFileToString(path);
  try {
    return Json::parse(text, callback);
  } catch (const Json::parse_error& e) {
    // Translate the byte offset into a line number.
    const size_t offset = std::min(static_cast<size_t>(e.byte), text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + offset, '\n'));
    throw InputError(path, line, std::string("invalid JSON: ") + e.what());
  } catch (const Json::exception& e) {
    // Number overflow (1e999) and similar: no position is known.
    throw InputError(path, 0, std::string("invalid JSON: ") + e.what());
  }
}

void CheckSchema(const Json& doc, const std::string& path, const std::string& schema,
                 int max_version) {
  if (!doc.is_object()) throw InputError(path, 0, "expected a JSON object");
  const std::string got = GetString(doc, "schema", path, "");
  if (got != schema) {
    throw InputError(path, 0, "schema: expected '" + schema + "', found '" + got + "'");
  }
  const double version = GetNumber(doc, "schema_version", path, "");
  if (version < 1 || version > max_version) {
    throw InputError(path, 0,
                     "schema_version: " + std::to_string(static_cast<int>(version)) +
                         " is not supported (this build reads up to " +
                         std::to_string(max_version) + ")");
  }
}

Json NewDocument(const std::string& schema, int version, const Provenance& provenance) {
  Json doc;
  doc["schema"] = schema;
  doc["schema_version"] = version;
  doc["provenance"] = Json::parse(ProvenanceToJson(provenance));
  return doc;
}

void WriteJsonFile(const std::string& path, const Json& doc, bool pretty) {
  // Readers reject non-UTF-8 text; anything else that slips in is replaced, not a crash.
  const std::string text = doc.dump(pretty ? 2 : -1, ' ', false, Json::error_handler_t::replace);
  WriteFileAtomically(path, [&](std::ostream& out) { out << text << "\n"; });
}

namespace {
std::string Where(const std::string& where, const char* key) {
  return where.empty() ? std::string(key) : where + "." + key;
}
}  // namespace

double GetNumber(const Json& j, const char* key, const std::string& path,
                 const std::string& where) {
  if (!j.is_object() || !j.contains(key)) {
    throw InputError(path, 0, Where(where, key) + ": missing");
  }
  return AsNumber(j.at(key), path, Where(where, key));
}

double AsNumber(const Json& j, const std::string& path, const std::string& where) {
  if (!j.is_number()) throw InputError(path, 0, where + ": expected a number");
  return j.get<double>();
}

long long GetInteger(const Json& j, const char* key, const std::string& path,
                     const std::string& where, long long min, long long max) {
  if (!j.is_object() || !j.contains(key)) {
    throw InputError(path, 0, Where(where, key) + ": missing");
  }
  return AsInteger(j.at(key), path, Where(where, key), min, max);
}

long long AsInteger(const Json& j, const std::string& path, const std::string& where, long long min,
                    long long max) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (j.is_number_integer()) {
    // Unsigned values above 2^63 do not fit a long long: compare as unsigned first.
    if (j.is_number_unsigned() &&
        j.get<unsigned long long>() > static_cast<unsigned long long>(max)) {
      throw InputError(path, 0, where + ": " + j.dump() + " is outside " + range);
    }
    const long long v = j.get<long long>();
    if (v < min || v > max)
      throw InputError(path, 0, where + ": " + j.dump() + " is outside " + range);
    return v;
  }
  if (j.is_number_float()) {
    const double v = j.get<double>();
    if (v != std::floor(v))
      throw InputError(path, 0, where + ": " + j.dump() + " is not an integer");
    if (!(v >= static_cast<double>(min) && v <= static_cast<double>(max))) {
      throw InputError(path, 0, where + ": " + j.dump() + " is outside " + range);
    }
    return static_cast<long long>(v);
  }
  throw InputError(path, 0, where + ": expected an integer");
}

std::string GetString(const Json& j, const char* key, const std::string& path,
                      const std::string& where) {
  if (!j.is_object() || !j.contains(key)) {
    throw InputError(path, 0, Where(where, key) + ": missing");
  }
  if (!j.at(key).is_string()) throw InputError(path, 0, Where(where, key) + ": expected a string");
  return j.at(key).get<std::string>();
}

const Json& GetArray(const Json& j, const char* key, const std::string& path,
                     const std::string& where) {
  if (!j.is_object() || !j.contains(key)) {
    throw InputError(path, 0, Where(where, key) + ": missing");
  }
  if (!j.at(key).is_array()) throw InputError(path, 0, Where(where, key) + ": expected an array");
  return j.at(key);
}

}  // namespace rs
