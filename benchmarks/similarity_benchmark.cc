// Fingerprint similarity (paper Eq. 2): the paper reports 0.029 ms per WiFi similarity with
// 44 MACs per fingerprint. Fingerprints here are random but realistic: each sees `n`
// transmitters out of a pool of 4n, with RSS uniform in [-95, -40] dBm (fixed seed).
#include <benchmark/benchmark.h>

#include <random>

#include "pipeline/radio/loops.h"
#include "pipeline/radio/similarity.h"

namespace {

std::vector<rs::RadioScan> RandomScans(int count, int per_scan, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, 4 * per_scan - 1);
  std::uniform_real_distribution<double> rss(-95.0, -40.0);
  std::vector<rs::RadioScan> scans(count);
  for (int i = 0; i < count; ++i) {
    scans[i].t_s = 10.0 * i;  // Far apart: one scan per fingerprint.
    scans[i].device = "phone0";
    std::vector<bool> used(4 * per_scan, false);
    while (static_cast<int>(scans[i].readings.size()) < per_scan) {
      const int k = pick(rng);
      if (used[k]) continue;
      used[k] = true;
      scans[i].readings.push_back({"ap" + std::to_string(k), rss(rng)});
    }
  }
  return scans;
}

rs::radio::FingerprintSet Fingerprints(int count, int per_scan) {
  return rs::radio::BuildFingerprints(RandomScans(count, per_scan, 7), rs::Technology::kWifi,
                                      rs::radio::FingerprintOptions());
}

// One Eq. 2 similarity (sorted merge) between fingerprints of state.range(0) transmitters.
void BM_Similarity(benchmark::State& state) {
  const auto set = Fingerprints(64, static_cast<int>(state.range(0)));
  size_t k = 0;
  for (auto _ : state) {
    const auto& a = set.fingerprints[k % 64];
    const auto& b = set.fingerprints[(k * 7 + 1) % 64];
    benchmark::DoNotOptimize(rs::radio::Similarity(a, b));
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Similarity)->Arg(20)->Arg(44)->Arg(170);

// Candidate search of one fingerprint against 2000 others through the inverted index.
void BM_InvertedIndexQuery(benchmark::State& state) {
  const auto set = Fingerprints(2000, static_cast<int>(state.range(0)));
  const rs::radio::InvertedIndex index(set.fingerprints);
  std::vector<double> scratch(set.fingerprints.size(), 0.0);
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        rs::radio::SimilarTo(set.fingerprints, index, i % 2000, 0, 0.7, &scratch));
    ++i;
  }
  state.SetItemsProcessed(state.iterations() * 2000);
}
BENCHMARK(BM_InvertedIndexQuery)->Arg(44);

// Revisited space: 200 places 1 m apart along a 200 m pass, each with its own random
// 44-of-176 transmitter fingerprint; the pass is driven state.range(0) times and every visit
// reads each transmitter with N(0, 2 dB) noise. DetectRadioLoops (defaults) with the place
// search (state.range(1) = 1) or the inverted index over every pair (0).
void BM_LoopSearch(benchmark::State& state) {
  const int passes = static_cast<int>(state.range(0)), places = 200, per_scan = 44;
  const auto bases = RandomScans(places, per_scan, 11);
  std::mt19937_64 rng(13);
  std::normal_distribution<double> noise(0.0, 2.0);
  std::vector<rs::RadioScan> scans;
  rs::Trajectory odometry;
  for (int n = 0; n < passes * places; ++n) {
    rs::RadioScan s = bases[n % places];
    s.t_s = 10.0 * n;
    for (auto& r : s.readings) r.rss_dbm += noise(rng);
    scans.push_back(s);
    odometry.push_back({s.t_s, rs::Se2(n, 0.0, 0.0)});
  }
  const auto set =
      rs::radio::BuildFingerprints(scans, rs::Technology::kWifi, rs::radio::FingerprintOptions());
  rs::radio::RadioModel model;
  model.lookup = {{0.0, 10, 12.0, 9.0, {}}, {1.0, 10, 2.0, 1.0, {}}};
  rs::radio::RadioLoopOptions options;
  if (state.range(1) == 0) options.place_similarity = 0.0;
  rs::radio::RadioLoopStats stats;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rs::radio::DetectRadioLoops(set, odometry, model, options, &stats));
  }
  state.counters["fingerprints"] = static_cast<double>(stats.num_fingerprints);
  state.counters["examined"] = static_cast<double>(stats.candidates_examined);
  state.counters["accepted"] = static_cast<double>(stats.accepted);
}
BENCHMARK(BM_LoopSearch)
    ->ArgsProduct({{1, 4, 16}, {0, 1}})
    ->ArgNames({"passes", "places"})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
