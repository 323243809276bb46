// Fingerprint similarity (paper Eq. 2) and an inverted index for finding similar pairs without
// an N x N matrix.
#pragma once

#include <vector>

#include "pipeline/radio/fingerprint.h"

namespace rs::radio {

// Eq. 2: s(a, b) = sum_{k in common} f_a[k] f_b[k] / (||f_a|| ||f_b||), where the sum runs over
// the transmitters both fingerprints saw and each norm runs over ALL transmitters of its own
// fingerprint (so transmitters seen by one side only lower the similarity). Computed by a
// sorted merge of the two id lists. 0 when either fingerprint is empty or they share nothing.
double Similarity(const Fingerprint& a, const Fingerprint& b, int* num_common = nullptr);

// transmitter -> list of (fingerprint index, feature), indices increasing.
//
// Prefix filtering (Bayardo, Ma, Srikant, "Scaling up all pairs similarity search", WWW 2007)
// for queries with a threshold of at least `min_similarity`: transmitters are ordered by how
// many fingerprints saw them (rarest first); each fingerprint b leaves out of the index its
// longest tail of most common transmitters whose norm ||b_tail|| <= min_similarity ||b||. A
// pair sharing no indexed transmitter then has, by Cauchy-Schwarz, Eq. 2 similarity
// a.b_tail / (||a|| ||b||) <= ||b_tail|| / ||b|| <= min_similarity, so it cannot pass: the
// search stays exact while the long posting lists of the common transmitters are never read.
// min_similarity = 0 indexes everything.
class InvertedIndex {
 public:
  struct Posting {
    int fingerprint;
    double feature;
  };
  explicit InvertedIndex(const std::vector<Fingerprint>& fingerprints, double min_similarity = 0.0);
  const std::vector<Posting>& Postings(int transmitter) const { return postings_[transmitter]; }
  int num_transmitters() const { return static_cast<int>(postings_.size()); }
  double min_similarity() const { return min_similarity_; }
  // ||b_tail|| of fingerprint b (0 when everything is indexed).
  double TailNorm(int fingerprint) const { return tail_norm_[fingerprint]; }

 private:
  std::vector<std::vector<Posting>> postings_;
  std::vector<double> tail_norm_;
  double min_similarity_ = 0.0;
};

// A pair (i < j) found by the index with its Eq. 2 similarity.
struct SimilarPair {
  int i = 0, j = 0;
  double similarity = 0.0;
  int num_common = 0;
};

// Accumulates dot products of fingerprint i with every fingerprint j in [j_begin, N) over their
// shared transmitters, using the index; returns every pair whose similarity exceeds
// `min_similarity`, sorted by j. `scratch` must hold N zeros on entry and holds them again on
// return (it is the sparse accumulator; reuse it across calls). Also reports how many j shared
// at least one indexed transmitter with i (`num_touched`). A j whose bound
// (dot over indexed transmitters + ||a|| ||b_tail||) / (||a|| ||b||) cannot exceed
// `min_similarity` is skipped without the exact merge. Throws std::invalid_argument if
// min_similarity is below the index's.
std::vector<SimilarPair> SimilarTo(const std::vector<Fingerprint>& fingerprints,
                                   const InvertedIndex& index, int i, int j_begin,
                                   double min_similarity, std::vector<double>* scratch,
                                   long long* num_touched = nullptr);

}  // namespace rs::radio
