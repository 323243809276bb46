// radioslam.radio_model v2 reader (v1 too: no quantiles) and writer.
#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/io/json_util.h"
#include "pipeline/radio/model.h"

namespace rs::radio {

constexpr char kModelSchema[] = "radioslam.radio_model";

void WriteRadioModelJson(const std::string& path, const RadioModel& model,
                         const Provenance& provenance) {
  Json doc = NewDocument(kModelSchema, 2, provenance);
  doc["technology"] = TechnologyName(model.technology);
  const FingerprintOptions& f = model.fingerprint;
  doc["fingerprint"] = {
      {"merge_window_s", f.merge_window_s}, {"merge_rule", f.merge_rule},
      {"transform", f.transform},           {"offset_dbm", f.offset_dbm},
      {"lte_offset_dbm", f.lte_offset_dbm}, {"min_transmitters", f.min_transmitters}};
  doc["bin_width"] = model.bin_width;
  doc["quantile_levels"] = model.quantile_levels;
  doc["training"] = {{"max_path_separation_m", model.max_path_separation_m},
                     {"min_bin_count", model.min_bin_count},
                     {"min_sigma_m", model.min_sigma_m},
                     {"num_fingerprints", model.num_fingerprints},
                     {"num_pairs", model.num_pairs}};
  Json bins = Json::array();
  for (const ModelBin& b : model.bins) {
    bins.push_back({{"s_lo", b.s_lo},
                    {"s_hi", b.s_hi},
                    {"count", b.count},
                    {"mean_s", b.mean_s},
                    {"mean_d_m", b.mean_d_m},
                    {"var_d_m2", b.var_d_m2},
                    {"d_quantiles_m", b.d_quantiles_m}});
  }
  doc["bins"] = std::move(bins);
  Json lookup = Json::array();
  for (const ModelKnot& k : model.lookup) {
    lookup.push_back({{"s", k.s},
                      {"count", k.count},
                      {"mean_d_m", k.mean_d_m},
                      {"var_d_m2", k.var_d_m2},
                      {"d_quantiles_m", k.d_quantiles_m}});
  }
  doc["lookup"] = std::move(lookup);
  WriteJsonFile(path, doc, true);
}

namespace {

int GetCount(const Json& j, const char* key, const std::string& path, const std::string& where) {
  const double v = GetNumber(j, key, path, where);
  if (!(v >= 0.0) || v != std::floor(v) || v > 2e9) {
    throw InputError(path, 0, where + "." + key + ": expected a non-negative integer");
  }
  return static_cast<int>(v);
}

const Json& GetObject(const Json& j, const char* key, const std::string& path) {
  if (!j.contains(key) || !j.at(key).is_object()) {
    throw InputError(path, 0, std::string(key) + ": expected an object");
  }
  return j.at(key);
}

// Strictly increasing levels in (0, 1).
std::vector<double> ReadLevels(const Json& doc, const std::string& path) {
  const Json& a = GetArray(doc, "quantile_levels", path, "");
  if (a.empty()) throw InputError(path, 0, "quantile_levels: must not be empty");
  std::vector<double> levels;
  for (size_t k = 0; k < a.size(); ++k) {
    const double v = AsNumber(a[k], path, "quantile_levels[" + std::to_string(k) + "]");
    if (!(v > 0.0 && v < 1.0) || (!levels.empty() && !(v > levels.back()))) {
      throw InputError(path, 0, "quantile_levels: must be strictly increasing in (0, 1)");
    }
    levels.push_back(v);
  }
  return levels;
}

// One quantile per level (none allowed when `may_be_empty`), >= 0 and non-decreasing.
std::vector<double> ReadQuantiles(const Json& j, size_t num_levels, bool may_be_empty,
                                  const std::string& path, const std::string& where) {
  const Json& a = GetArray(j, "d_quantiles_m", path, where);
  if (a.empty() && may_be_empty) return {};
  if (a.size() != num_levels) {
    throw InputError(path, 0, where + ".d_quantiles_m: expected one value per quantile level");
  }
  std::vector<double> q;
  for (size_t k = 0; k < a.size(); ++k) {
    const double v = AsNumber(a[k], path, where + ".d_quantiles_m[" + std::to_string(k) + "]");
    if (!(v >= 0.0) || (!q.empty() && v < q.back())) {
      throw InputError(path, 0, where + ".d_quantiles_m: must be >= 0 and non-decreasing");
    }
    q.push_back(v);
  }
  return q;
}

}  // namespace

RadioModel ReadRadioModelJson(const std::string& path) {
  const Json doc = ReadJsonFile(path);
  CheckSchema(doc, path, kModelSchema, 2);
  const bool v2 = GetNumber(doc, "schema_version", path, "") >= 2;
  RadioModel model;
  if (v2) model.quantile_levels = ReadLevels(doc, path);
  const size_t num_levels = model.quantile_levels.size();
  const std::string tech = GetString(doc, "technology", path, "");
  model.technology = TechnologyOrThrow(tech, path, 0, "technology");
  const Json& f = GetObject(doc, "fingerprint", path);
  FingerprintOptions& fo = model.fingerprint;
  fo.merge_window_s = GetNumber(f, "merge_window_s", path, "fingerprint");
  fo.merge_rule = GetString(f, "merge_rule", path, "fingerprint");
  fo.transform = GetString(f, "transform", path, "fingerprint");
  fo.offset_dbm = GetNumber(f, "offset_dbm", path, "fingerprint");
  fo.lte_offset_dbm = GetNumber(f, "lte_offset_dbm", path, "fingerprint");
  fo.min_transmitters = GetCount(f, "min_transmitters", path, "fingerprint");
  try {
    fo.Check();
  } catch (const OptionError& e) {
    throw InputError(path, 0, std::string("fingerprint.") + e.what());
  }
  model.bin_width = GetNumber(doc, "bin_width", path, "");
  if (!(model.bin_width > 0.0 && model.bin_width <= 1.0)) {
    throw InputError(path, 0, "bin_width: must be in (0, 1]");
  }
  const Json& t = GetObject(doc, "training", path);
  model.max_path_separation_m = GetNumber(t, "max_path_separation_m", path, "training");
  model.min_bin_count = GetCount(t, "min_bin_count", path, "training");
  model.min_sigma_m = GetNumber(t, "min_sigma_m", path, "training");
  model.num_fingerprints = GetCount(t, "num_fingerprints", path, "training");
  model.num_pairs = static_cast<long long>(GetNumber(t, "num_pairs", path, "training"));

  const Json& bins = GetArray(doc, "bins", path, "");
  for (size_t k = 0; k < bins.size(); ++k) {
    const std::string where = "bins[" + std::to_string(k) + "]";
    ModelBin b;
    b.s_lo = GetNumber(bins[k], "s_lo", path, where);
    b.s_hi = GetNumber(bins[k], "s_hi", path, where);
    b.count = GetCount(bins[k], "count", path, where);
    b.mean_s = GetNumber(bins[k], "mean_s", path, where);
    b.mean_d_m = GetNumber(bins[k], "mean_d_m", path, where);
    b.var_d_m2 = GetNumber(bins[k], "var_d_m2", path, where);
    if (!(b.s_lo < b.s_hi)) throw InputError(path, 0, where + ": s_lo must be < s_hi");
    if (b.var_d_m2 < 0.0 || b.mean_d_m < 0.0) {
      throw InputError(path, 0, where + ": mean_d_m and var_d_m2 must be >= 0");
    }
    if (v2) b.d_quantiles_m = ReadQuantiles(bins[k], num_levels, b.count == 0, path, where);
    model.bins.push_back(b);
  }
  const Json& lookup = GetArray(doc, "lookup", path, "");
  if (lookup.empty()) throw InputError(path, 0, "lookup: must not be empty");
  for (size_t k = 0; k < lookup.size(); ++k) {
    const std::string where = "lookup[" + std::to_string(k) + "]";
    ModelKnot knot;
    knot.s = GetNumber(lookup[k], "s", path, where);
    knot.count = GetCount(lookup[k], "count", path, where);
    knot.mean_d_m = GetNumber(lookup[k], "mean_d_m", path, where);
    knot.var_d_m2 = GetNumber(lookup[k], "var_d_m2", path, where);
    if (knot.s < 0.0 || knot.s > 1.0) throw InputError(path, 0, where + ".s: must be in [0, 1]");
    if (knot.mean_d_m < 0.0) throw InputError(path, 0, where + ".mean_d_m: must be >= 0");
    if (!(knot.var_d_m2 > 0.0)) throw InputError(path, 0, where + ".var_d_m2: must be > 0");
    if (k > 0 && !(knot.s > model.lookup.back().s)) {
      throw InputError(path, 0, where + ".s: knots must have strictly increasing s");
    }
    if (k > 0 && knot.mean_d_m > model.lookup.back().mean_d_m) {
      throw InputError(path, 0, where + ".mean_d_m: must not increase with s");
    }
    if (v2) knot.d_quantiles_m = ReadQuantiles(lookup[k], num_levels, false, path, where);
    model.lookup.push_back(knot);
  }
  return model;
}

RadioModel ReadRadioModelJson(const std::string& path, Technology technology) {
  RadioModel model = ReadRadioModelJson(path);
  if (model.technology != technology) {
    throw InputError(path, 0,
                     std::string("technology: the model is for ") +
                         TechnologyName(model.technology) + ", the stage runs on " +
                         TechnologyName(technology));
  }
  return model;
}

}  // namespace rs::radio
