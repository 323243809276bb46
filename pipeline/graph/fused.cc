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

// A closure's ends as travelled distances, the smaller first, with the session of each.
struct TravelEnds {
  double a = 0.0, b = 0.0;
  int session_a = 0, session_b = 0;
  bool operator<(const TravelEnds& o) const { return a < o.a; }
};

TravelEnds Ends(const Constraint& c, const Trajectory& odometry, const std::vector<double>& path_m,
                const std::vector<double>& segment_starts_s) {
  const double t_a = std::min(c.t_i_s, c.t_j_s), t_b = std::max(c.t_i_s, c.t_j_s);
  return {InterpolateScalar(odometry, path_m, t_a), InterpolateScalar(odometry, path_m, t_b),
          SessionOf(segment_starts_s, t_a), SessionOf(segment_starts_s, t_b)};
}

// Both ends within window_m of travel, in the same sessions (travel across a session
// boundary includes the jump between the sessions' frames: not a distance).
bool SamePlaces(const TravelEnds& x, const TravelEnds& y, double window_m) {
  return x.session_a == y.session_a && x.session_b == y.session_b &&
         std::abs(x.a - y.a) <= window_m && std::abs(x.b - y.b) <= window_m;
}

}  // namespace

std::vector<bool> TiedClosures(const std::vector<ConstraintFile>& files, const Trajectory& odometry,
                               const std::vector<double>& segment_starts_s,
                               const std::vector<std::string>& tied_sources, double window_m) {
  std::vector<const Constraint*> all;
  for (const ConstraintFile& f : files) {
    for (const Constraint& c : f.constraints) all.push_back(&c);
  }
  std::vector<bool> tied(all.size(), false);
  if (tied_sources.empty() || odometry.empty()) return tied;
  const std::vector<double> path_m = CumulativeDistance(odometry);
  // The kept closures of the other sources, sorted by their first end.
  std::vector<TravelEnds> ties;
  for (const Constraint* c : all) {
    if (c->type == Constraint::Type::kDistance && !Listed(tied_sources, c->source) &&
        !RejectedBySolve(*c)) {
      ties.push_back(Ends(*c, odometry, path_m, segment_starts_s));
    }
  }
  std::sort(ties.begin(), ties.end());
  for (size_t k = 0; k < all.size(); ++k) {
    const Constraint& c = *all[k];
    if (c.type != Constraint::Type::kDistance || !Listed(tied_sources, c.source)) continue;
    const TravelEnds e = Ends(c, odometry, path_m, segment_starts_s);
    TravelEnds low;
    low.a = e.a - window_m;
    auto it = std::lower_bound(ties.begin(), ties.end(), low);
    for (; it != ties.end() && it->a <= e.a + window_m && !tied[k]; ++it) {
      tied[k] = SamePlaces(e, *it, window_m);
    }
  }
  return tied;
}

std::vector<ConstraintFile> DropTiedClosures(const std::vector<ConstraintFile>& files,
                                             const Trajectory& odometry,
                                             const std::vector<double>& segment_starts_s,
                                             const std::vector<std::string>& tied_sources,
                                             double window_m, int* num_dropped) {
  const std::vector<bool> tied =
      TiedClosures(files, odometry, segment_starts_s, tied_sources, window_m);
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
