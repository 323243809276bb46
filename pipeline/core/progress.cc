#include "pipeline/core/progress.h"

#include <cstdio>

namespace rs {

Progress::Progress(std::string label, size_t total, double interval_s)
    : label_(std::move(label)), total_(total), interval_s_(interval_s) {
  start_ = last_ = std::chrono::steady_clock::now();
}

void Progress::Update(size_t done) {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_s_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (total_ > 0) {
    std::fprintf(stderr, "[%s] %zu/%zu (%.0f%%) %.1f s\n", label_.c_str(), done, total_,
                 100.0 * static_cast<double>(done) / static_cast<double>(total_), elapsed);
  } else {
    std::fprintf(stderr, "[%s] %zu %.1f s\n", label_.c_str(), done, elapsed);
  }
}

void Progress::Done() {
  if (done_) return;
  done_ = true;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "[%s] done in %.2f s\n", label_.c_str(), elapsed);
}

}  // namespace rs
