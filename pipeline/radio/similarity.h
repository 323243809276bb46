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
class InvertedIndex {
 public:
  struct Posting {
    int fingerprint;
    double feature;
  };
  explicit InvertedIndex(const std::vector<Fingerprint>& fingerprints);
  const std::vector<Posting>& Postings(int transmitter) const { return postings_[transmitter]; }
  int num_transmitters() const { return static_cast<int>(postings_.size()); }

 private:
  std::vector<std::vector<Posting>> postings_;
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
// at least one transmitter with i (`num_touched`).
std::vector<SimilarPair> SimilarTo(const std::vector<Fingerprint>& fingerprints,
                                   const InvertedIndex& index, int i, int j_begin,
                                   double min_similarity, std::vector<double>* scratch,
                                   long long* num_touched = nullptr);

}  // namespace rs::radio
