// Atomic output: write to "<path>.tmp.<pid>", then rename over <path>. A failed stage
// leaves no partial file that make would take as up to date.
#pragma once

#include <fstream>
#include <functional>
#include <string>

namespace rs {

// Calls `write` with a stream to a temp file beside `path`, then renames it to `path`.
// Throws std::runtime_error (and removes the temp file) if writing fails.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                         bool binary = false);

// Convenience for text content.
void WriteTextAtomically(const std::string& path, const std::string& content);

// Creates the parent directories of `path`.
void EnsureParentDir(const std::string& path);

// Reads a whole file; throws InputError(path) when it cannot be opened.
std::string ReadFileToString(const std::string& path);

}  // namespace rs
