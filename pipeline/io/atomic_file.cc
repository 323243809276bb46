#include "pipeline/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "pipeline/core/error.h"

namespace rs {
namespace {

namespace fs = std::filesystem;

OutputTransaction* g_transaction = nullptr;

// POSIX NAME_MAX on every file system the pipeline targets.
constexpr size_t kNameMax = 255;

std::string ErrnoText() { return std::strerror(errno); }

// Writes all of `data` to `fd`.
bool WriteAll(int fd, const std::string& data) {
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

// Creates a temp file for `path` exclusively, writes `content` and returns its name.
std::string WriteTempFile(const std::string& path, const std::string& content) {
  std::string name = TempFileTemplate(path);
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
    throw std::runtime_error("cannot create a temp file for " + path + ": " + ErrnoText());
  // mkstemp creates mode 0600; outputs get the usual 0666 & ~umask.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  const bool ok = ::fchmod(fd, 0666 & ~mask) == 0 && WriteAll(fd, content);
  const std::string error = ok ? "" : ErrnoText();
  if (::close(fd) != 0 || !ok) {
    std::remove(name.c_str());
    throw std::runtime_error("write failed for " + path + ": " + error);
  }
  return name;
}

void RenameOver(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
  }
}

}  // namespace

std::string TempFileTemplate(const std::string& path) {
  const fs::path p(path);
  const std::string dir = p.parent_path().string();
  const std::string suffix = ".tmp.XXXXXX";
  std::string base = p.filename().string();
  // "." + base + suffix must fit NAME_MAX; cut the base (bytes, not characters: fine, the
  // temp name is never shown as text of the target).
  const size_t room = kNameMax - 1 - suffix.size();
  if (base.size() > room) base.resize(room);
  return (dir.empty() ? "" : dir + "/") + "." + base + suffix;
}

void EnsureParentDir(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
}

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                         bool binary) {
  if (fs::path(path).filename().string().size() > kNameMax) {
    throw InputError(path, 0, "file name is longer than 255 bytes");
  }
  if (fs::is_directory(path)) throw InputError(path, 0, "output path is a directory");
  EnsureParentDir(path);
  std::ostringstream buffer(binary ? std::ios::out | std::ios::binary : std::ios::out);
  write(buffer);
  if (!buffer) throw std::runtime_error("write failed for " + path);
  const std::string tmp = WriteTempFile(path, buffer.str());
  if (g_transaction == nullptr) {
    RenameOver(tmp, path);
    return;
  }
  // A second write of the same target within a transaction replaces the first.
  for (auto& [old_tmp, target] : g_transaction->pending_) {
    if (target == path) {
      std::remove(old_tmp.c_str());
      old_tmp = tmp;
      return;
    }
  }
  g_transaction->pending_.emplace_back(tmp, path);
}

void WriteTextAtomically(const std::string& path, const std::string& content) {
  WriteFileAtomically(path, [&](std::ostream& out) { out << content; });
}

OutputTransaction::OutputTransaction() {
  if (g_transaction != nullptr) throw std::logic_error("OutputTransaction: one is already open");
  g_transaction = this;
}

OutputTransaction::~OutputTransaction() {
  for (const auto& [tmp, target] : pending_) std::remove(tmp.c_str());
  g_transaction = nullptr;
}

void OutputTransaction::Commit() {
  g_transaction = nullptr;
  std::vector<std::pair<std::string, std::string>> pending;
  pending.swap(pending_);
  for (size_t i = 0; i < pending.size(); ++i) {
    try {
      RenameOver(pending[i].first, pending[i].second);
    } catch (...) {
      for (size_t k = i + 1; k < pending.size(); ++k) std::remove(pending[k].first.c_str());
      throw;
    }
  }
}

std::string CurrentPath(const std::string& path) {
  if (g_transaction != nullptr) {
    for (const auto& [tmp, target] : g_transaction->pending_) {
      if (target == path) return tmp;
    }
  }
  return path;
}

std::string ReadFileToString(const std::string& requested) {
  const std::string path = CurrentPath(requested);
  if (fs::is_directory(path)) throw InputError(requested, 0, "is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(requested, 0, "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace rs
