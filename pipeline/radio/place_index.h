// Places for the radio loop search: fingerprints clustered by Eq. 2 similarity so that a query
// compares against a bounded set of fingerprints per place, not against every revisit.
//
// Eq. 2 is the cosine of the angle between two non-negative feature vectors (every norm runs
// over all transmitters of its own fingerprint, missing transmitters count as 0), and the angle
// between unit vectors is a metric on the sphere, so the triangle inequality holds:
//   angle(i, j) >= |angle(i, L) - angle(j, L)|   and   angle(i, L) <= angle(i, j) + angle(j, L).
// Leader clustering (Hartigan 1975, "Clustering Algorithms", ch. 3) in time order: a fingerprint
// joins the place whose leader (its first fingerprint) is most similar if that similarity is at
// least place_similarity (angle theta_p), else it leads a new place. Every member j of place P
// then has angle(j, L_P) <= theta_p, so any j with s(i, j) > min_similarity (angle theta_s) lies in
// a place with angle(i, L_P) <= theta_p + theta_s: the candidate places of i (the query uses the
// tighter radius of the place's anchors instead of theta_p).
//
// Only the first max_anchors members of each place (in time order) are anchors. A query returns
// the anchors of the candidate places; when no place has more members than max_anchors, that is
// every fingerprint that can pass min_similarity (an exact search). Places grow with the area
// covered and anchors are bounded per place, so a query costs O(places + anchors of nearby
// places) however often the space is revisited.
#pragma once

#include <vector>

#include "pipeline/radio/fingerprint.h"

namespace rs::radio {

class PlaceIndex {
 public:
  // Clusters `fingerprints` (in their order; they must outlive the index) for queries at
  // min_similarity. place_similarity in (0, 1); max_anchors >= 1.
  PlaceIndex(const std::vector<Fingerprint>& fingerprints, double place_similarity, int max_anchors,
             double min_similarity);

  int num_places() const { return static_cast<int>(leaders_.size()); }
  int PlaceOf(int n) const { return place_[n]; }
  bool IsAnchor(int n) const { return anchor_rank_[n] >= 0; }
  // Number of fingerprints that are anchors.
  int num_anchors() const { return num_anchors_; }

  // Anchors j (any index, j != i) that can have s(i, j) > min_similarity by the triangle
  // inequality (place bound, then the per-anchor bound |angle(i, L) - angle(j, L)|), sorted by
  // index. Every anchor with s(i, j) > min_similarity is returned.
  std::vector<int> CandidateAnchors(int i) const;

 private:
  // Eq. 2 similarity of fingerprint `fp` to every leader, via the leaders' postings.
  void LeaderSimilarities(const Fingerprint& fp, std::vector<double>* sim,
                          std::vector<int>* touched) const;
  void AddLeader(int n);

  struct Posting {
    int place;
    double feature;
  };
  const std::vector<Fingerprint>& fingerprints_;
  double theta_s_rad_;                         // Angle of min_similarity, with slack.
  std::vector<int> leaders_;                   // Place -> fingerprint index of its leader.
  std::vector<std::vector<int>> anchors_;      // Place -> its anchors, increasing.
  std::vector<double> anchor_radius_rad_;      // Place -> max angle(anchor, leader).
  std::vector<double> min_leader_similarity_;  // Place -> cos(radius + theta_s).
  // Some place reaches similarity <= 0, so every place is a candidate of every query (places
  // sharing no transmitter have similarity 0).
  bool every_place_in_reach_ = false;
  std::vector<std::vector<Posting>> postings_;  // Transmitter -> leaders that saw it.
  std::vector<int> place_;                      // Fingerprint -> place.
  std::vector<int> anchor_rank_;                // Fingerprint -> rank in its place, or -1.
  std::vector<double> angle_to_leader_rad_;     // Fingerprint -> angle to its leader.
  int num_anchors_ = 0;
};

}  // namespace rs::radio
