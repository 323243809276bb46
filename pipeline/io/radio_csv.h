// Radio logs as CSV, as an Android logger writes them. The first line names the columns
// (any order; extra columns are ignored; fields may be double-quoted):
//   WiFi: timestamp,BSSID,SSID,level,frequency[,device]      (ScanResult fields, level in dBm)
//   LTE:  timestamp,ci,pci,earfcn,rsrp[,device]               (CellInfoLte, RSRP in dBm)
// Rows with the same timestamp and device, one after another, form one scan. Without a
// device column the device is the file name without ".csv". The scan time is
//   t_s = timestamp * time_unit + clock offset of the device.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"

namespace rs {

struct RadioCsvOptions {
  // WiFi / LTE CSV files; relative paths are relative to the campaign input's directory.
  std::vector<std::string> wifi_files;
  std::vector<std::string> lte_files;
  // Unit of the timestamp column: "s", "ms", "us" or "ns".
  std::string time_unit = "ms";
  // Per-device clock offsets added to the timestamps, "device=offset_s" entries (s).
  std::vector<std::string> clock_offsets;
  // LTE transmitter id: "earfcn_pci" -> "lte:<earfcn>:<pci>", "ci" -> "lte:ci:<ci>".
  std::string lte_id = "earfcn_pci";

  void Visit(FieldVisitor& v);
  void Check() const;
  // Offset of a device (0 when not listed) (s).
  double ClockOffset(const std::string& device) const;
};

// Each reader throws InputError(path, line, "column 'x': ...") on malformed rows.
std::vector<RadioScan> ReadWifiCsv(const std::string& path, const RadioCsvOptions& options);
std::vector<RadioScan> ReadLteCsv(const std::string& path, const RadioCsvOptions& options);

// Every file of the options, resolved against base_dir, merged and sorted by time (stable).
std::vector<RadioScan> ReadRadioCsvFiles(const std::string& base_dir,
                                         const RadioCsvOptions& options);
// The resolved paths, for provenance.
std::vector<std::string> RadioCsvFiles(const std::string& base_dir, const RadioCsvOptions& options);

}  // namespace rs
