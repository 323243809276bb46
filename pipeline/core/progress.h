// Progress reports on stderr for long loops, at most one line per interval.
#pragma once

#include <chrono>
#include <string>

namespace rs {

class Progress {
 public:
  // `label` names the loop; `total` is the number of steps (0 when unknown).
  Progress(std::string label, size_t total, double interval_s = 2.0);
  // Call once per step with the number of steps done so far.
  void Update(size_t done);
  // Prints the final line with the elapsed time.
  void Done();

 private:
  std::string label_;
  size_t total_;
  double interval_s_;
  std::chrono::steady_clock::time_point start_, last_;
  bool done_ = false;
};

}  // namespace rs
