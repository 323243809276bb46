// Error types. Stages map InputError to exit code 2 and any other exception to 1.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace rs {

// Bad input or config: a file, an optional line (0 = none) or field, and what is wrong.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, const std::string& what)
      : std::runtime_error(Format(file, line, what)), file_(file), line_(line) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  static std::string Format(const std::string& file, int line, const std::string& what) {
    return line > 0 ? file + ":" + std::to_string(line) + ": " + what : file + ": " + what;
  }
  std::string file_;
  int line_;
};

// Strict number parsing: the whole token must be a finite number.
bool ParseDouble(const std::string& token, double* value);
bool ParseInt(const std::string& token, long long* value);

// Text readers take UTF-8 only (strings flow into JSON, which must be UTF-8). Returns the
// byte offset of the first invalid sequence, or std::string::npos when `text` is valid.
size_t FindInvalidUtf8(const std::string& text);
// Throws InputError(path, line_no, "not UTF-8 text ...") unless `line` is valid UTF-8.
void CheckUtf8(const std::string& line, const std::string& path, int line_no);

// Splits on a single delimiter character, keeping empty fields.
std::vector<std::string> SplitFields(const std::string& line, char delimiter);
// Splits on runs of spaces/tabs, dropping empty fields.
std::vector<std::string> SplitWhitespace(const std::string& line);

}  // namespace rs
