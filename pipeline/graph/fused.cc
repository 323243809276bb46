#include "pipeline/graph/fused.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "pipeline/core/trajectory.h"

namespace rs {

namespace {

bool Listed(const std::vector<std::string>& list, const std::string& name) {
  return std::find(list.begin(), list.end(), name) != list.end();
}

bool Kept(const Constraint& c) {
  for (const auto& [key, value] : c.attributes) {
    if (key == "robust_weight") return value >= 0.5;
  }
  return true;
}

// A closure's ends as travelled distances, the smaller first.
std::pair<double, double> Ends(const Constraint& c, const Trajectory& odometry,
                               const std::vector<double>& path_m) {
  const double a = TravelAt(odometry, path_m, c.t_i_s), b = TravelAt(odometry, path_m, c.t_j_s);
  return {std::min(a, b), std::max(a, b)};
}

}  // namespace

std::vector<bool> TiedClosures(const std::vector<ConstraintFile>& files, const Trajectory& odometry,
                               const std::vector<std::string>& tied_sources, double window_m) {
  std::vector<const Constraint*> all;
  for (const ConstraintFile& f : files) {
    for (const Constraint& c : f.constraints) all.push_back(&c);
  }
  std::vector<bool> tied(all.size(), false);
  if (tied_sources.empty() || odometry.empty()) return tied;
  const std::vector<double> path_m = CumulativeDistance(odometry);
  // The kept closures of the other sources, sorted by their first end.
  std::vector<std::pair<double, double>> ties;
  for (const Constraint* c : all) {
    if (c->type == Constraint::Type::kDistance && !Listed(tied_sources, c->source) && Kept(*c)) {
      ties.push_back(Ends(*c, odometry, path_m));
    }
  }
  std::sort(ties.begin(), ties.end());
  for (size_t k = 0; k < all.size(); ++k) {
    const Constraint& c = *all[k];
    if (c.type != Constraint::Type::kDistance || !Listed(tied_sources, c.source)) continue;
    const auto [a, b] = Ends(c, odometry, path_m);
    auto it = std::lower_bound(ties.begin(), ties.end(), std::make_pair(a - window_m, -1e300));
    for (; it != ties.end() && it->first <= a + window_m && !tied[k]; ++it) {
      tied[k] = std::abs(it->second - b) <= window_m;
    }
  }
  return tied;
}

std::vector<ConstraintFile> DropTiedClosures(const std::vector<ConstraintFile>& files,
                                             const Trajectory& odometry,
                                             const std::vector<std::string>& tied_sources,
                                             double window_m, int* num_dropped) {
  const std::vector<bool> tied = TiedClosures(files, odometry, tied_sources, window_m);
  std::vector<ConstraintFile> out;
  size_t k = 0;
  int dropped = 0;
  for (const ConstraintFile& f : files) {
    out.push_back({f.path, {}});
    for (const Constraint& c : f.constraints) {
      if (tied[k++]) {
        ++dropped;
        continue;
      }
      out.back().constraints.push_back(c);
    }
  }
  if (num_dropped != nullptr) *num_dropped = dropped;
  return out;
}

}  // namespace rs
