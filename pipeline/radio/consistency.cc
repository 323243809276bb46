#include "pipeline/radio/consistency.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>
#include <tuple>
#include <utility>

#include "pipeline/core/error.h"
#include "pipeline/core/trajectory.h"

namespace rs::radio {

void ConsistencyOptions::Visit(FieldVisitor& v) {
  v.Field("method", &method,
          "none | sequence: keep only closures corroborated by nearby consistent closures");
  v.Field("window_m", &window_m, "supporters' ends lie within this path distance (m)");
  v.Field("min_support", &min_support, "supporters needed to keep a closure");
  v.Field("tolerance_sigma", &tolerance_sigma,
          "closure standard deviations allowed in the pairwise test");
  v.Field("drift_per_m", &drift_per_m, "odometry displacement error per m of path (m/m)");
}

void ConsistencyOptions::Check() const {
  Require(method == "none" || method == "sequence", "method", "must be none or sequence");
  Require(std::isfinite(window_m) && window_m > 0.0, "window_m", "must be > 0");
  Require(min_support >= 1, "min_support", "must be >= 1");
  Require(std::isfinite(tolerance_sigma) && tolerance_sigma >= 0.0, "tolerance_sigma",
          "must be >= 0");
  Require(std::isfinite(drift_per_m) && drift_per_m >= 0.0 && drift_per_m <= 1.0, "drift_per_m",
          "must be in [0, 1]");
}

namespace {

// A closure's ends on the odometry: travelled distance, position and session of each end.
struct Ends {
  bool valid = false;
  double s_i = 0, s_j = 0;
  Eigen::Vector2d p_i, p_j;
  int session_i = 0, session_j = 0;
};

std::vector<Ends> Locate(const std::vector<Constraint>& closures, const Trajectory& odometry,
                         const std::vector<double>& segment_starts_s) {
  const std::vector<double> path_m = CumulativeDistance(odometry);
  std::vector<Ends> out(closures.size());
  for (size_t k = 0; k < closures.size(); ++k) {
    const Constraint& c = closures[k];
    if (c.type != Constraint::Type::kDistance) continue;
    const auto a = InterpolateAt(odometry, std::min(c.t_i_s, c.t_j_s));
    const auto b = InterpolateAt(odometry, std::max(c.t_i_s, c.t_j_s));
    if (!a || !b) continue;
    Ends& e = out[k];
    e.valid = true;
    e.s_i = InterpolateScalar(odometry, path_m, std::min(c.t_i_s, c.t_j_s));
    e.s_j = InterpolateScalar(odometry, path_m, std::max(c.t_i_s, c.t_j_s));
    e.p_i = a->translation();
    e.p_j = b->translation();
    e.session_i = SessionOf(segment_starts_s, std::min(c.t_i_s, c.t_j_s));
    e.session_j = SessionOf(segment_starts_s, std::max(c.t_i_s, c.t_j_s));
  }
  return out;
}

// Travel (m) at the first and the last odometry pose of each session (`segment_starts_s` as
// SessionOf; one session when empty): where each session's path starts and ends.
std::vector<std::pair<double, double>> SessionTravelSpans(
    const Trajectory& odometry, const std::vector<double>& segment_starts_s) {
  std::vector<std::pair<double, double>> spans;
  const std::vector<double> path_m = CumulativeDistance(odometry);
  for (size_t k = 0; k < odometry.size(); ++k) {
    const size_t session = static_cast<size_t>(SessionOf(segment_starts_s, odometry[k].t_s));
    while (spans.size() <= session) spans.emplace_back(path_m[k], path_m[k]);
    spans[session].second = path_m[k];
  }
  return spans;
}

// The pairwise test of the header for closures c and d with located ends.
bool PairConsistent(const Constraint& c, const Ends& ec, const Constraint& d, const Ends& ed,
                    const ConsistencyOptions& o) {
  const double ds_i = std::abs(ed.s_i - ec.s_i), ds_j = std::abs(ed.s_j - ec.s_j);
  const double a = (ed.p_i - ec.p_i).norm(), b = (ed.p_j - ec.p_j).norm();
  const double bound = c.distance_m + d.distance_m +
                       o.tolerance_sigma * std::hypot(c.sigma_m, d.sigma_m) +
                       o.drift_per_m * (ds_i + ds_j);
  return std::abs(a - b) <= bound;
}

// An end of the closure lies within window_m of the start or the end of its session's path
// (spans: SessionTravelSpans), where a run of matches is cut short.
bool NearPathEnd(const Ends& e, const std::vector<std::pair<double, double>>& spans,
                 double window_m) {
  const auto near = [&](double s, int session) {
    if (session < 0 || session >= static_cast<int>(spans.size())) return true;
    const auto& [start_m, end_m] = spans[static_cast<size_t>(session)];
    return s < start_m + window_m || s > end_m - window_m;
  };
  return near(e.s_i, e.session_i) || near(e.s_j, e.session_j);
}

// d can support c: its ends lie within window_m of c's along both passes, in the same sessions
// (odometry displacements across a session gap are not measured), and it shares no fingerprint
// with c (not an independent match).
bool Neighbour(const Constraint& c, const Ends& e, const Constraint& d, const Ends& f,
               double window_m) {
  if (std::abs(f.s_j - e.s_j) > window_m) return false;
  if (f.session_i != e.session_i || f.session_j != e.session_j) return false;
  const double ti = std::min(c.t_i_s, c.t_j_s), tj = std::max(c.t_i_s, c.t_j_s);
  const double ui = std::min(d.t_i_s, d.t_j_s), uj = std::max(d.t_i_s, d.t_j_s);
  return ti != ui && tj != uj;
}

}  // namespace

std::vector<int> CountSupport(const std::vector<Constraint>& closures, const Trajectory& odometry,
                              const ConsistencyOptions& options, ConsistencyStats* stats,
                              const std::vector<double>& segment_starts_s) {
  ConsistencyStats local;
  local.num_input = static_cast<long long>(closures.size());
  const std::vector<Ends> ends = Locate(closures, odometry, segment_starts_s);
  // Located closures sorted by the first end's travel.
  std::vector<int> order;
  for (size_t k = 0; k < ends.size(); ++k) {
    if (ends[k].valid) order.push_back(static_cast<int>(k));
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](int x, int y) { return ends[x].s_i < ends[y].s_i; });
  std::vector<double> s_sorted;
  for (int k : order) s_sorted.push_back(ends[k].s_i);
  std::vector<int> support(closures.size(), -1);
  const auto spans = SessionTravelSpans(odometry, segment_starts_s);
  for (int k : order) {
    const Ends& e = ends[k];
    const Constraint& c = closures[k];
    int n = 0;
    const auto lo = std::lower_bound(s_sorted.begin(), s_sorted.end(), e.s_i - options.window_m);
    const auto hi = std::upper_bound(s_sorted.begin(), s_sorted.end(), e.s_i + options.window_m);
    for (auto it = lo; it != hi; ++it) {
      const int m = order[it - s_sorted.begin()];
      const Ends& f = ends[m];
      const Constraint& d = closures[m];
      if (m == k || !Neighbour(c, e, d, f, options.window_m)) continue;
      ++local.pairs_tested;
      if (PairConsistent(c, e, d, f, options)) ++n;
    }
    // A run that a session's start or end cuts short cannot show its supporters: such a
    // closure is not judged (kNotJudged) unless it has enough anyway.
    support[k] =
        n < options.min_support && NearPathEnd(e, spans, options.window_m) ? kNotJudged : n;
  }
  if (stats != nullptr) *stats = local;
  return support;
}

std::vector<Constraint> FilterConsistent(const std::vector<Constraint>& closures,
                                         const Trajectory& odometry,
                                         const ConsistencyOptions& options, ConsistencyStats* stats,
                                         const std::vector<double>& segment_starts_s) {
  ConsistencyStats local;
  local.num_input = static_cast<long long>(closures.size());
  if (options.method == "none") {
    if (stats != nullptr) *stats = local;
    return closures;
  }
  const std::vector<int> support =
      CountSupport(closures, odometry, options, &local, segment_starts_s);
  std::vector<Constraint> out;
  for (size_t k = 0; k < closures.size(); ++k) {
    // Constraints the test cannot locate (support -1) are kept.
    if (support[k] < 0 || support[k] >= options.min_support) {
      out.push_back(closures[k]);
    } else {
      ++local.num_rejected;
    }
  }
  if (stats != nullptr) *stats = local;
  return out;
}

std::string ConsistencyStatsJson(const ConsistencyStats& s) {
  std::ostringstream o;
  o << "{\"num_input\":" << s.num_input << ",\"num_rejected\":" << s.num_rejected
    << ",\"pairs_tested\":" << s.pairs_tested << "}";
  return o.str();
}

void MergeOptions::Visit(FieldVisitor& v) {
  v.Field("cell_m", &cell_m,
          "closures whose ends share a cell this long on both passes become one (combined "
          "information) (m); 0 = off");
}

void MergeOptions::Check() const {
  Require(std::isfinite(cell_m) && cell_m >= 0.0, "cell_m", "must be >= 0");
}

namespace {

// A closure's similarity attribute (0 when it has none).
double Similarity(const Constraint& c) {
  for (const auto& [name, value] : c.attributes) {
    if (name == "similarity") return value;
  }
  return 0.0;
}

// The combined closure of one cell's members (indices into `closures`, in input order): the
// information-weighted distance and the summed information (1/sigma^2). For "within" closures
// the combined bound is exact where the poses are beyond every member's bound (the hinge costs
// sum to one quadratic there) and looser between the smallest and the largest bound.
Constraint Combine(const std::vector<Constraint>& closures, const std::vector<int>& members) {
  int best = members.front();
  double info = 0.0, weighted = 0.0;
  for (int k : members) {
    const Constraint& c = closures[k];
    const double w = 1.0 / (c.sigma_m * c.sigma_m);
    info += w;
    weighted += w * c.distance_m;
    if (Similarity(c) > Similarity(closures[best])) best = k;
  }
  Constraint out = closures[best];
  out.distance_m = weighted / info;
  out.sigma_m = 1.0 / std::sqrt(info);
  out.attributes.emplace_back("merged_count", static_cast<double>(members.size()));
  return out;
}

}  // namespace

std::vector<Constraint> MergeClosures(const std::vector<Constraint>& closures,
                                      const Trajectory& odometry, const MergeOptions& options,
                                      MergeStats* stats,
                                      const std::vector<double>& segment_starts_s) {
  MergeStats local;
  local.num_input = static_cast<long long>(closures.size());
  if (options.cell_m <= 0.0) {
    local.num_output = local.num_input;
    if (stats != nullptr) *stats = local;
    return closures;
  }
  const std::vector<Ends> ends = Locate(closures, odometry, segment_starts_s);
  // Per cell (source, sessions of both ends, cell of s_i, cell of s_j): its members; per
  // input: the cell it starts. A cell never spans a session gap.
  using CellKey = std::tuple<std::string, int, int, long long, long long>;
  std::map<CellKey, std::vector<int>> cells;
  std::vector<std::vector<int>*> starts(closures.size(), nullptr);
  for (size_t k = 0; k < closures.size(); ++k) {
    if (!ends[k].valid || !(closures[k].sigma_m > 0.0)) continue;
    const CellKey key(closures[k].source, ends[k].session_i, ends[k].session_j,
                      static_cast<long long>(std::floor(ends[k].s_i / options.cell_m)),
                      static_cast<long long>(std::floor(ends[k].s_j / options.cell_m)));
    std::vector<int>& members = cells[key];
    if (members.empty()) starts[k] = &members;
    members.push_back(static_cast<int>(k));
  }
  std::vector<Constraint> out;
  for (size_t k = 0; k < closures.size(); ++k) {
    if (starts[k] != nullptr) {
      out.push_back(Combine(closures, *starts[k]));
    } else if (!ends[k].valid || !(closures[k].sigma_m > 0.0)) {
      out.push_back(closures[k]);
    }
  }
  local.num_output = static_cast<long long>(out.size());
  if (stats != nullptr) *stats = local;
  return out;
}

std::string MergeStatsJson(const MergeStats& s) {
  std::ostringstream o;
  o << "{\"num_input\":" << s.num_input << ",\"num_output\":" << s.num_output << "}";
  return o.str();
}

}  // namespace rs::radio
