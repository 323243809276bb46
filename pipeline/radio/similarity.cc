#include "pipeline/radio/similarity.h"

#include <algorithm>

namespace rs::radio {

double Similarity(const Fingerprint& a, const Fingerprint& b, int* num_common) {
  double dot = 0.0;
  int common = 0;
  size_t p = 0, q = 0;
  const size_t na = a.ids.size(), nb = b.ids.size();
  while (p < na && q < nb) {
    const int ia = a.ids[p], ib = b.ids[q];
    if (ia == ib) {
      dot += a.features[p] * b.features[q];
      ++common;
      ++p;
      ++q;
    } else if (ia < ib) {
      ++p;
    } else {
      ++q;
    }
  }
  if (num_common != nullptr) *num_common = common;
  const double denom = a.norm * b.norm;
  return denom > 0.0 ? dot / denom : 0.0;
}

InvertedIndex::InvertedIndex(const std::vector<Fingerprint>& fingerprints) {
  int max_id = -1;
  for (const Fingerprint& fp : fingerprints) {
    if (!fp.ids.empty()) max_id = std::max(max_id, fp.ids.back());
  }
  postings_.resize(max_id + 1);
  for (size_t n = 0; n < fingerprints.size(); ++n) {
    const Fingerprint& fp = fingerprints[n];
    for (size_t k = 0; k < fp.ids.size(); ++k) {
      postings_[fp.ids[k]].push_back({static_cast<int>(n), fp.features[k]});
    }
  }
}

std::vector<SimilarPair> SimilarTo(const std::vector<Fingerprint>& fingerprints,
                                   const InvertedIndex& index, int i, int j_begin,
                                   double min_similarity, std::vector<double>* scratch,
                                   long long* num_touched) {
  std::vector<double>& dot = *scratch;
  const Fingerprint& a = fingerprints[i];
  // Every j with a shared transmitter. Contributions to dot[j] are added in increasing
  // transmitter order, as in Similarity(), so both give bit-identical values.
  std::vector<int> touched;
  for (size_t k = 0; k < a.ids.size(); ++k) {
    if (a.ids[k] >= index.num_transmitters()) continue;
    const auto& list = index.Postings(a.ids[k]);
    auto it =
        std::lower_bound(list.begin(), list.end(), j_begin,
                         [](const InvertedIndex::Posting& p, int j) { return p.fingerprint < j; });
    for (; it != list.end(); ++it) {
      if (dot[it->fingerprint] == 0.0) touched.push_back(it->fingerprint);
      dot[it->fingerprint] += a.features[k] * it->feature;
    }
  }
  std::sort(touched.begin(), touched.end());
  std::vector<SimilarPair> out;
  for (int j : touched) {
    const Fingerprint& b = fingerprints[j];
    const double s = a.norm * b.norm > 0.0 ? dot[j] / (a.norm * b.norm) : 0.0;
    dot[j] = 0.0;
    if (s > min_similarity) {
      SimilarPair pair{i, j, s, 0};
      // Exact recomputation by sorted merge: same value as Similarity() and gives num_common.
      pair.similarity = Similarity(a, b, &pair.num_common);
      if (pair.similarity > min_similarity) out.push_back(pair);
    }
  }
  if (num_touched != nullptr) *num_touched += static_cast<long long>(touched.size());
  return out;
}

}  // namespace rs::radio
