#include "pipeline/eval/trajectory_error.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pipeline/core/trajectory.h"

namespace rs {

ErrorStats ComputeErrorStats(std::vector<double> values) {
  ErrorStats s;
  s.n = static_cast<int>(values.size());
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double sum = 0.0, sum_sq = 0.0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
  }
  s.mean = sum / s.n;
  s.rmse = std::sqrt(sum_sq / s.n);
  double var = 0.0;
  for (double v : values) var += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(var / s.n);
  s.min = values.front();
  s.max = values.back();
  const size_t m = values.size() / 2;
  s.median = values.size() % 2 ? values[m] : 0.5 * (values[m - 1] + values[m]);
  return s;
}

Association AssociateByTime(const Trajectory& reference, const Trajectory& estimate,
                            double max_dt_s) {
  Association a;
  const bool ref_shorter = reference.size() <= estimate.size();
  const Trajectory& shorter = ref_shorter ? reference : estimate;
  const Trajectory& longer = ref_shorter ? estimate : reference;
  if (longer.empty()) return a;
  for (size_t k = 0; k < shorter.size(); ++k) {
    const int j = NearestIndex(longer, shorter[k].t_s);
    if (std::abs(longer[j].t_s - shorter[k].t_s) > max_dt_s) continue;
    a.reference.push_back(ref_shorter ? static_cast<int>(k) : j);
    a.estimate.push_back(ref_shorter ? j : static_cast<int>(k));
  }
  return a;
}

AteResult ComputeAte(const Trajectory& reference, const Trajectory& estimate, double max_dt_s,
                     const std::string& align) {
  if (align != "none" && align != "se2") throw std::invalid_argument("align: " + align);
  const Association a = AssociateByTime(reference, estimate, max_dt_s);
  AteResult out;
  out.num_matched = static_cast<int>(a.reference.size());
  if (align == "se2") {
    std::vector<Eigen::Vector2d> e, r;
    for (size_t k = 0; k < a.reference.size(); ++k) {
      e.push_back(estimate[a.estimate[k]].world_from_robot.translation());
      r.push_back(reference[a.reference[k]].world_from_robot.translation());
    }
    out.reference_from_estimate = AlignSe2(e, r);
  }
  std::vector<double> trans, rot;
  for (size_t k = 0; k < a.reference.size(); ++k) {
    const StampedPose& est = estimate[a.estimate[k]];
    const Se2 aligned = out.reference_from_estimate * est.world_from_robot;
    const Se2& ref = reference[a.reference[k]].world_from_robot;
    trans.push_back((ref.translation() - aligned.translation()).norm());
    rot.push_back(std::abs(NormalizeAngle(ref.theta() - aligned.theta())));
    out.aligned_estimate.push_back({est.t_s, aligned});
  }
  out.translation_m = ComputeErrorStats(trans);
  out.rotation_rad = ComputeErrorStats(rot);
  return out;
}

RpeResult ComputeRpe(const Trajectory& reference, const Trajectory& estimate, double max_dt_s,
                     double delta, const std::string& delta_unit) {
  if (delta_unit != "m" && delta_unit != "frames") {
    throw std::invalid_argument("delta_unit: " + delta_unit);
  }
  const Association a = AssociateByTime(reference, estimate, max_dt_s);
  const size_t n = a.reference.size();
  std::vector<std::pair<size_t, size_t>> pairs;
  if (delta_unit == "frames") {
    const size_t step = std::max<size_t>(1, static_cast<size_t>(std::llround(delta)));
    for (size_t i = 0; i + step < n; i += step) pairs.push_back({i, i + step});
  } else {
    // evo's rule (evo.core.filters.filter_pairs_by_path, consecutive pairs, on the
    // estimate): the ids are the poses where the estimate's path since the previous id
    // reaches delta, starting from the first pose but not including it; pairs join
    // consecutive ids. So `evo_rpe --delta 10 --delta_unit m` counts the same pairs.
    std::vector<size_t> ids;
    double path_m = 0.0;
    for (size_t k = 1; k < n; ++k) {
      path_m += (estimate[a.estimate[k]].world_from_robot.translation() -
                 estimate[a.estimate[k - 1]].world_from_robot.translation())
                    .norm();
      if (path_m >= delta) {
        ids.push_back(k);
        path_m = 0.0;
      }
    }
    for (size_t k = 1; k < ids.size(); ++k) pairs.push_back({ids[k - 1], ids[k]});
  }
  std::vector<double> trans, rot;
  for (const auto& [i, j] : pairs) {
    const Se2 q = Between(reference[a.reference[i]].world_from_robot,
                          reference[a.reference[j]].world_from_robot);
    const Se2 p =
        Between(estimate[a.estimate[i]].world_from_robot, estimate[a.estimate[j]].world_from_robot);
    const Se2 e = q.Inverse() * p;
    trans.push_back(e.translation().norm());
    rot.push_back(std::abs(e.theta()));
  }
  RpeResult out;
  out.num_pairs = static_cast<int>(pairs.size());
  out.translation_m = ComputeErrorStats(trans);
  out.rotation_rad = ComputeErrorStats(rot);
  return out;
}

std::vector<SessionError> SessionErrors(const Trajectory& reference, const Trajectory& aligned,
                                        const std::vector<double>& session_starts_s,
                                        const std::vector<std::string>& names, double max_dt_s) {
  auto session_of = [&](double t_s) {
    return static_cast<size_t>(SessionOf(session_starts_s, t_s));
  };
  std::vector<SessionError> out(session_starts_s.size() + 1);
  std::vector<Trajectory> parts(out.size());
  for (const StampedPose& p : aligned) parts[session_of(p.t_s)].push_back(p);
  std::vector<std::vector<double>> errors(out.size());
  const Association a = AssociateByTime(reference, aligned, max_dt_s);
  for (size_t k = 0; k < a.reference.size(); ++k) {
    const StampedPose& est = aligned[a.estimate[k]];
    const Se2& ref = reference[a.reference[k]].world_from_robot;
    errors[session_of(est.t_s)].push_back(
        (ref.translation() - est.world_from_robot.translation()).norm());
  }
  for (size_t s = 0; s < out.size(); ++s) {
    out[s].name = s < names.size() ? names[s] : "session" + std::to_string(s);
    out[s].num_poses = static_cast<int>(parts[s].size());
    out[s].length_m = PathLength(parts[s]);
    out[s].ate_m = ComputeErrorStats(errors[s]);
  }
  return out;
}

SessionShare ShareWithin(const std::vector<SessionError>& sessions, double within_m) {
  SessionShare share;
  for (const SessionError& s : sessions) {
    if (s.ate_m.n == 0) continue;
    ++share.scored;
    if (s.ate_m.mean <= within_m) ++share.within;
  }
  return share;
}

}  // namespace rs
