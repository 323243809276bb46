#include "pipeline/radio/similarity.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

InvertedIndex::InvertedIndex(const std::vector<Fingerprint>& fingerprints, double min_similarity)
    : tail_norm_(fingerprints.size(), 0.0), min_similarity_(min_similarity) {
  int max_id = -1;
  for (const Fingerprint& fp : fingerprints) {
    if (!fp.ids.empty()) max_id = std::max(max_id, fp.ids.back());
  }
  postings_.resize(max_id + 1);
  // Rank of each transmitter in the global order: rarest first, ties by id.
  std::vector<long long> count(max_id + 1, 0);
  for (const Fingerprint& fp : fingerprints) {
    for (int id : fp.ids) ++count[id];
  }
  std::vector<int> by_rank(max_id + 1);
  for (int t = 0; t <= max_id; ++t) by_rank[t] = t;
  std::stable_sort(by_rank.begin(), by_rank.end(),
                   [&](int a, int b) { return count[a] < count[b]; });
  std::vector<int> rank(max_id + 1);
  for (int r = 0; r <= max_id; ++r) rank[by_rank[r]] = r;
  // A margin of 1e-9 keeps round-off in the tail norm from dropping a borderline pair.
  const double limit = std::max(0.0, min_similarity - 1e-9);
  std::vector<size_t> order;
  for (size_t n = 0; n < fingerprints.size(); ++n) {
    const Fingerprint& fp = fingerprints[n];
    order.resize(fp.ids.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return rank[fp.ids[a]] > rank[fp.ids[b]]; });
    // Most common first: grow the tail while its norm stays within limit * ||b||.
    std::vector<bool> indexed(fp.ids.size(), true);
    double tail2 = 0.0;
    const double max_tail2 = limit * limit * fp.norm * fp.norm;
    for (size_t k : order) {
      const double next = tail2 + fp.features[k] * fp.features[k];
      if (next > max_tail2) break;
      tail2 = next;
      indexed[k] = false;
    }
    tail_norm_[n] = std::sqrt(tail2);
    for (size_t k = 0; k < fp.ids.size(); ++k) {
      if (indexed[k]) postings_[fp.ids[k]].push_back({static_cast<int>(n), fp.features[k]});
    }
  }
}

std::vector<SimilarPair> SimilarTo(const std::vector<Fingerprint>& fingerprints,
                                   const InvertedIndex& index, int i, int j_begin,
                                   double min_similarity, std::vector<double>* scratch,
                                   long long* num_touched) {
  if (min_similarity < index.min_similarity()) {
    throw std::invalid_argument("SimilarTo: threshold below the inverted index's");
  }
  std::vector<double>& dot = *scratch;
  const Fingerprint& a = fingerprints[i];
  // Every j with a shared indexed transmitter, and the dot product over those.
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
    const double denom = a.norm * b.norm;
    // Upper bound of Eq. 2: the un-indexed tail contributes at most ||a|| ||b_tail||.
    const double bound = denom > 0.0 ? (dot[j] + a.norm * index.TailNorm(j)) / denom : 0.0;
    dot[j] = 0.0;
    if (bound > min_similarity - 1e-9) {
      SimilarPair pair{i, j, bound, 0};
      // Exact recomputation by sorted merge: same value as Similarity() and gives num_common.
      pair.similarity = Similarity(a, b, &pair.num_common);
      if (pair.similarity > min_similarity) out.push_back(pair);
    }
  }
  if (num_touched != nullptr) *num_touched += static_cast<long long>(touched.size());
  return out;
}

}  // namespace rs::radio
