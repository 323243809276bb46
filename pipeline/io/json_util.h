// Helpers for reading and writing versioned JSON documents. Include only from .cc files
// that serialize formats (nlohmann/json is heavy to compile).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "pipeline/io/provenance.h"

namespace rs {

using Json = nlohmann::json;

// Parses a file; syntax errors become InputError(path, line).
Json ReadJsonFile(const std::string& path);
// The same with a parser callback (nlohmann's parser_callback_t: it sees every element as it
// is parsed and may drop it from the tree by returning false).
Json ReadJsonFile(const std::string& path, const Json::parser_callback_t& callback);

// Checks "schema" and "schema_version" (must not exceed `max_version`).
void CheckSchema(const Json& doc, const std::string& path, const std::string& schema,
                 int max_version);

// Starts a document with schema, version and provenance.
Json NewDocument(const std::string& schema, int version, const Provenance& provenance);

// Writes with atomic rename; compact unless `pretty`.
void WriteJsonFile(const std::string& path, const Json& doc, bool pretty = false);

// Typed accessors that throw InputError(path, 0, "<where>: ...").
double GetNumber(const Json& j, const char* key, const std::string& path, const std::string& where);
std::string GetString(const Json& j, const char* key, const std::string& path,
                      const std::string& where);
const Json& GetArray(const Json& j, const char* key, const std::string& path,
                     const std::string& where);
double AsNumber(const Json& j, const std::string& path, const std::string& where);
// An integer in [min, max] (a JSON number with no fraction: -1, 2.5 and 1e30 are rejected).
long long GetInteger(const Json& j, const char* key, const std::string& path,
                     const std::string& where, long long min, long long max);
long long AsInteger(const Json& j, const std::string& path, const std::string& where, long long min,
                    long long max);

}  // namespace rs
