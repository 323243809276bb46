#include "pipeline/io/radio_csv.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "pipeline/core/error.h"
#include "pipeline/io/campaign.h"

namespace rs {
namespace {

namespace fs = std::filesystem;

// Splits one CSV line; fields may be double-quoted ("" is a quote inside quotes).
bool SplitCsv(const std::string& line, std::vector<std::string>* out) {
  out->clear();
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field.push_back('"');
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field.push_back(c);
      }
    } else if (c == '"' && field.empty()) {
      quoted = true;
    } else if (c == ',') {
      out->push_back(field);
      field.clear();
    } else {
      field.push_back(c);
    }
  }
  out->push_back(field);
  return !quoted;
}

double UnitSeconds(const std::string& unit) {
  if (unit == "s") return 1.0;
  if (unit == "ms") return 1e-3;
  if (unit == "us") return 1e-6;
  return 1e-9;
}

// One CSV file with named columns; `row` gets a field accessor and the line number.
class CsvTable {
 public:
  CsvTable(const std::string& path, const std::vector<std::string>& required)
      : path_(path), in_(path) {
    if (!in_) throw InputError(path, 0, "cannot open file");
    std::string line;
    if (!std::getline(in_, line)) throw InputError(path, 0, "empty file (expected a header)");
    line_no_ = 1;
    CheckUtf8(line, path, 1);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> names;
    if (!SplitCsv(line, &names)) throw InputError(path, 1, "unterminated quote in header");
    for (size_t k = 0; k < names.size(); ++k) {
      if (!column_.emplace(names[k], k).second) {
        throw InputError(path, 1, "column '" + names[k] + "' appears twice");
      }
    }
    for (const std::string& r : required) {
      if (!column_.count(r)) throw InputError(path, 1, "missing column '" + r + "'");
    }
    num_columns_ = names.size();
  }

  bool Has(const std::string& name) const { return column_.count(name) > 0; }

  // Next data row; false at the end. Blank lines and '#' lines are skipped.
  bool Next() {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_no_;
      CheckUtf8(line, path_, line_no_);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty() || line[0] == '#') continue;
      if (!SplitCsv(line, &fields_)) throw InputError(path_, line_no_, "unterminated quote");
      if (fields_.size() != num_columns_) {
        throw InputError(path_, line_no_,
                         "expected " + std::to_string(num_columns_) + " fields, found " +
                             std::to_string(fields_.size()));
      }
      return true;
    }
    return false;
  }

  const std::string& Text(const std::string& name) const { return fields_[column_.at(name)]; }
  double Number(const std::string& name) const {
    double v;
    if (!ParseDouble(Text(name), &v)) Fail(name, "'" + Text(name) + "' is not a number");
    return v;
  }
  long long Integer(const std::string& name, long long lo, long long hi) const {
    long long v;
    if (!ParseInt(Text(name), &v) || v < lo || v > hi) {
      Fail(name, "'" + Text(name) + "' is not an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
    }
    return v;
  }
  [[noreturn]] void Fail(const std::string& name, const std::string& what) const {
    throw InputError(path_, line_no_, "column '" + name + "': " + what);
  }
  int line_no() const { return line_no_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::map<std::string, size_t> column_;
  size_t num_columns_ = 0;
  std::vector<std::string> fields_;
  int line_no_ = 0;
};

void Append(std::vector<RadioScan>* scans, double t_s, Technology tech, const std::string& device,
            RssReading reading) {
  if (scans->empty() || scans->back().t_s != t_s || scans->back().device != device) {
    scans->push_back({t_s, tech, device, {}});
  }
  scans->back().readings.push_back(std::move(reading));
}

std::string DefaultDevice(const std::string& path) {
  std::string stem = fs::path(path).filename().string();
  if (stem.size() > 4 && stem.substr(stem.size() - 4) == ".csv") stem.resize(stem.size() - 4);
  return stem;
}

double Rss(const CsvTable& t, const std::string& column) {
  const double v = t.Number(column);
  if (v < -160.0 || v > 0.0) t.Fail(column, t.Text(column) + " dBm is outside [-160, 0]");
  return v;
}

// The row's device (the "device" column, else `file_device`, the file's stem) and its time in
// seconds on the campaign clock (timestamp in options.time_unit plus the device's offset).
double DeviceTime(const CsvTable& t, const RadioCsvOptions& options, const std::string& file_device,
                  std::string* device) {
  *device = t.Has("device") ? t.Text("device") : file_device;
  if (device->empty()) t.Fail("device", "empty");
  const double ts = t.Number("timestamp");
  if (ts < 0.0) t.Fail("timestamp", "must be >= 0");
  return ts * UnitSeconds(options.time_unit) + options.ClockOffset(*device);
}

}  // namespace

void RadioCsvOptions::Visit(FieldVisitor& v) {
  v.Field("wifi_files", &wifi_files, "WiFi CSV files (relative to the input's directory)");
  v.Field("lte_files", &lte_files, "LTE CSV files (relative to the input's directory)");
  v.Field("time_unit", &time_unit, "unit of the timestamp column: s | ms | us | ns");
  v.Field("clock_offsets", &clock_offsets, "per-device clock offsets, 'device=offset_s'");
  v.Field("lte_id", &lte_id, "LTE transmitter id: earfcn_pci | ci");
}

void RadioCsvOptions::Check() const {
  Require(time_unit == "s" || time_unit == "ms" || time_unit == "us" || time_unit == "ns",
          "time_unit", "must be s, ms, us or ns");
  Require(lte_id == "earfcn_pci" || lte_id == "ci", "lte_id", "must be 'earfcn_pci' or 'ci'");
  for (const std::string& entry : clock_offsets) {
    const size_t eq = entry.find('=');
    double v;
    Require(eq != std::string::npos && eq > 0 && ParseDouble(entry.substr(eq + 1), &v),
            "clock_offsets", "entries must be 'device=offset_s'");
  }
}

double RadioCsvOptions::ClockOffset(const std::string& device) const {
  for (const std::string& entry : clock_offsets) {
    const size_t eq = entry.find('=');
    double v = 0.0;
    if (eq != std::string::npos && entry.substr(0, eq) == device &&
        ParseDouble(entry.substr(eq + 1), &v)) {
      return v;
    }
  }
  return 0.0;
}

std::vector<RadioScan> ReadWifiCsv(const std::string& path, const RadioCsvOptions& options) {
  CsvTable t(path, {"timestamp", "BSSID", "SSID", "level", "frequency"});
  const std::string file_device = DefaultDevice(path);
  std::vector<RadioScan> scans;
  while (t.Next()) {
    std::string device;
    const double t_s = DeviceTime(t, options, file_device, &device);
    std::string bssid = t.Text("BSSID");
    bool ok = bssid.size() == 17;
    for (size_t i = 0; ok && i < 17; ++i) {
      ok = i % 3 == 2 ? bssid[i] == ':' : std::isxdigit(static_cast<unsigned char>(bssid[i]));
      bssid[i] = static_cast<char>(std::tolower(static_cast<unsigned char>(bssid[i])));
    }
    if (!ok) t.Fail("BSSID", "'" + t.Text("BSSID") + "' is not a MAC address");
    const double level_dbm = Rss(t, "level");
    if (!(t.Number("frequency") > 0.0)) t.Fail("frequency", "must be positive (MHz)");
    Append(&scans, t_s, Technology::kWifi, device, {bssid, level_dbm});
  }
  return scans;
}

std::vector<RadioScan> ReadLteCsv(const std::string& path, const RadioCsvOptions& options) {
  CsvTable t(path, {"timestamp", "ci", "pci", "earfcn", "rsrp"});
  const std::string file_device = DefaultDevice(path);
  std::vector<RadioScan> scans;
  while (t.Next()) {
    std::string device;
    const double t_s = DeviceTime(t, options, file_device, &device);
    const long long ci = t.Integer("ci", 0, 268435455);  // 28-bit E-UTRAN cell identity.
    const long long pci = t.Integer("pci", 0, 503);
    const long long earfcn = t.Integer("earfcn", 0, 262143);
    const double rsrp_dbm = Rss(t, "rsrp");
    const std::string id = options.lte_id == "ci"
                               ? "lte:ci:" + std::to_string(ci)
                               : LteCellId(static_cast<int>(earfcn), static_cast<int>(pci));
    Append(&scans, t_s, Technology::kLte, device, {id, rsrp_dbm});
  }
  return scans;
}

std::vector<std::string> RadioCsvFiles(const std::string& base_dir,
                                       const RadioCsvOptions& options) {
  std::vector<std::string> out;
  for (const auto* list : {&options.wifi_files, &options.lte_files}) {
    for (const std::string& f : *list) {
      out.push_back(fs::path(f).is_absolute() ? f : (fs::path(base_dir) / f).string());
    }
  }
  return out;
}

std::vector<RadioScan> ReadRadioCsvFiles(const std::string& base_dir,
                                         const RadioCsvOptions& options) {
  const std::vector<std::string> paths = RadioCsvFiles(base_dir, options);
  std::vector<RadioScan> all;
  for (size_t i = 0; i < paths.size(); ++i) {
    std::vector<RadioScan> s = i < options.wifi_files.size() ? ReadWifiCsv(paths[i], options)
                                                             : ReadLteCsv(paths[i], options);
    all.insert(all.end(), std::make_move_iterator(s.begin()), std::make_move_iterator(s.end()));
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const RadioScan& a, const RadioScan& b) { return a.t_s < b.t_s; });
  return all;
}

}  // namespace rs
