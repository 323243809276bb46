// Atomic output. A file is written to a temp file created exclusively (mkstemp, so a planted
// symlink or file is never followed) in the target's directory, then renamed over the
// target. A failed stage leaves no partial file that make would take as up to date.
//
// A stage that writes several files opens one OutputTransaction around its work: the writes
// then only create temp files, and Commit() renames them all at the end, in write order. A
// stage that fails on a later file thus leaves every earlier output as it was.
#pragma once

#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace rs {

// Writes `path` atomically: calls `write` with a stream, then renames the temp file to
// `path` (at once, or at OutputTransaction::Commit when a transaction is open). Throws
// std::runtime_error (and removes the temp file) if writing fails.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                         bool binary = false);

// Convenience for text content.
void WriteTextAtomically(const std::string& path, const std::string& content);

// Name of a temp file for `path`: hidden, in the same directory, the last six characters
// replaced by mkstemp. Its file name never exceeds 255 bytes (the target name is shortened).
std::string TempFileTemplate(const std::string& path);

// All-or-nothing outputs of one stage (see the file comment). At most one is open at a time.
class OutputTransaction {
 public:
  OutputTransaction();
  // Removes the temp files of an uncommitted transaction.
  ~OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;

  // Renames every temp file over its target, in write order.
  void Commit();

 private:
  friend void WriteFileAtomically(const std::string&, const std::function<void(std::ostream&)>&,
                                  bool);
  friend std::string CurrentPath(const std::string&);
  std::vector<std::pair<std::string, std::string>> pending_;  // (temp, target).
};

// The file holding the newest content written to `path`: its temp file while an open
// transaction holds it, else `path` itself. A stage that reads back one of its own outputs
// (e.g. images composed into another) reads this.
std::string CurrentPath(const std::string& path);

// Creates the parent directories of `path`.
void EnsureParentDir(const std::string& path);

// Reads a whole file; throws InputError(path) when it cannot be opened or is a directory.
std::string ReadFileToString(const std::string& path);

}  // namespace rs
