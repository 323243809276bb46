#include "pipeline/radio/place_index.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rs::radio {

namespace {

// Slack on angle bounds (rad): acos amplifies rounding near 1, and the bounds must only ever
// admit too much, never too little.
constexpr double kAngleSlackRad = 1e-6;

double AngleRad(double similarity) { return std::acos(std::clamp(similarity, -1.0, 1.0)); }

}  // namespace

PlaceIndex::PlaceIndex(const std::vector<Fingerprint>& fingerprints, double place_similarity,
                       int max_anchors, double min_similarity)
    : fingerprints_(fingerprints),
      theta_s_rad_(AngleRad(min_similarity) + kAngleSlackRad),
      place_(fingerprints.size(), -1),
      anchor_rank_(fingerprints.size(), -1),
      angle_to_leader_rad_(fingerprints.size(), 0.0) {
  if (!(place_similarity > 0.0 && place_similarity < 1.0) || max_anchors < 1) {
    throw std::invalid_argument("PlaceIndex: place_similarity must be in (0, 1), max_anchors >= 1");
  }
  std::vector<double> sim;
  std::vector<int> touched;
  for (int n = 0; n < static_cast<int>(fingerprints.size()); ++n) {
    LeaderSimilarities(fingerprints[n], &sim, &touched);
    int best = -1;
    for (int p : touched) {
      if (best < 0 || sim[p] > sim[best] || (sim[p] == sim[best] && p < best)) best = p;
    }
    if (best >= 0 && sim[best] >= place_similarity) {
      place_[n] = best;
      angle_to_leader_rad_[n] = AngleRad(sim[best]);
    } else {
      AddLeader(n);
    }
    std::vector<int>& anchors = anchors_[place_[n]];
    if (static_cast<int>(anchors.size()) < max_anchors) {
      anchor_rank_[n] = static_cast<int>(anchors.size());
      anchors.push_back(n);
      anchor_radius_rad_[place_[n]] =
          std::max(anchor_radius_rad_[place_[n]], angle_to_leader_rad_[n]);
      ++num_anchors_;
    }
  }
  // A place is in reach of i when angle(i, L) <= radius + theta_s, i.e. s(i, L) >= this.
  for (double radius : anchor_radius_rad_) {
    const double reach = radius + theta_s_rad_;
    min_leader_similarity_.push_back(reach >= AngleRad(0.0) ? -1.0 : std::cos(reach));
  }
  every_place_in_reach_ = std::any_of(min_leader_similarity_.begin(), min_leader_similarity_.end(),
                                      [](double s) { return s <= 0.0; });
}

void PlaceIndex::AddLeader(int n) {
  const int p = static_cast<int>(leaders_.size());
  leaders_.push_back(n);
  anchors_.emplace_back();
  anchor_radius_rad_.push_back(0.0);
  place_[n] = p;
  angle_to_leader_rad_[n] = 0.0;
  const Fingerprint& fp = fingerprints_[n];
  for (size_t k = 0; k < fp.ids.size(); ++k) {
    if (fp.ids[k] >= static_cast<int>(postings_.size())) postings_.resize(fp.ids[k] + 1);
    postings_[fp.ids[k]].push_back({p, fp.features[k]});
  }
}

void PlaceIndex::LeaderSimilarities(const Fingerprint& fp, std::vector<double>* sim,
                                    std::vector<int>* touched) const {
  sim->assign(leaders_.size(), 0.0);
  touched->clear();
  // Contributions in increasing transmitter order, as in Similarity().
  for (size_t k = 0; k < fp.ids.size(); ++k) {
    if (fp.ids[k] >= static_cast<int>(postings_.size())) continue;
    for (const Posting& post : postings_[fp.ids[k]]) {
      if ((*sim)[post.place] == 0.0) touched->push_back(post.place);
      (*sim)[post.place] += fp.features[k] * post.feature;
    }
  }
  for (int p : *touched) {
    const double denom = fp.norm * fingerprints_[leaders_[p]].norm;
    (*sim)[p] = denom > 0.0 ? (*sim)[p] / denom : 0.0;
  }
}

std::vector<int> PlaceIndex::CandidateAnchors(int i) const {
  std::vector<double> sim;
  std::vector<int> places;
  LeaderSimilarities(fingerprints_[i], &sim, &places);
  if (every_place_in_reach_) {
    places.resize(leaders_.size());  // Even places sharing no transmitter are in reach.
    for (int p = 0; p < num_places(); ++p) places[p] = p;
  }
  std::vector<int> out;
  for (int p : places) {
    if (sim[p] < min_leader_similarity_[p]) continue;
    const double angle_i = AngleRad(sim[p]);
    for (int j : anchors_[p]) {
      if (j != i && std::abs(angle_i - angle_to_leader_rad_[j]) <= theta_s_rad_) out.push_back(j);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace rs::radio
