// One input of each reader fuzz target (tests/fuzz/fuzz_*.cc, run by `make fuzz`), shared with
// the regression test that replays the committed seeds and crashers (fuzz_regression_test.cc).
// The property: a reader either succeeds or throws InputError (exit 2 in a stage). Any other
// exception escapes, and libFuzzer reports it as a crash, as it does memory errors.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "pipeline/core/error.h"
#include "pipeline/io/carmen.h"
#include "pipeline/io/config.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/ilc20.h"
#include "pipeline/io/json_util.h"
#include "pipeline/io/parse.h"
#include "pipeline/io/radio_csv.h"
#include "pipeline/io/strict_yaml.h"

namespace rs {
namespace fuzz {

// A per-process scratch file holding `bytes` (the readers take paths).
inline std::string ScratchFile(const std::string& name, const std::string& bytes) {
  const std::string dir =
      std::filesystem::temp_directory_path().string() + "/rs-fuzz-" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return path;
}

template <class Fn>
void ExpectOnlyInputErrors(Fn fn) {
  try {
    fn();
  } catch (const InputError&) {
  }
}

// Every JSON intermediate reader of the io layer on one document.
inline void Json(const std::string& bytes) {
  const std::string path = ScratchFile("doc.json", bytes);
  ExpectOnlyInputErrors([&] {
    std::vector<double> starts;
    ReadTrajectoryJson(path, &starts);
  });
  ExpectOnlyInputErrors([&] { ReadRadioScansJson(path); });
  ExpectOnlyInputErrors([&] { ReadConstraintsJson(path); });
}

// The scans reader on "<scans.json>\n--PLY--\n<scans.ply>" (one half may be empty).
inline void Ply(const std::string& bytes) {
  const std::string kSplit = "\n--PLY--\n";
  const size_t split = bytes.find(kSplit);
  const std::string json = split == std::string::npos ? "" : bytes.substr(0, split);
  const std::string ply = split == std::string::npos ? bytes : bytes.substr(split + kSplit.size());
  const std::string json_path = ScratchFile("scans.json", json);
  const std::string ply_path = ScratchFile("scans.ply", ply);
  ExpectOnlyInputErrors([&] { ReadScans(json_path, ply_path); });
}

// The CARMEN reader under each clock mode.
inline void Carmen(const std::string& bytes) {
  const std::string path = ScratchFile("log.log", bytes);
  for (const char* clock : {"auto", "log", "sequence"}) {
    CarmenOptions options;
    options.timestamps = clock;
    ExpectOnlyInputErrors([&] { CarmenCampaign(ReadCarmenLog(path, options), "fuzz", options); });
  }
}

// An ILC 2.0 trace.
inline void Ilc20(const std::string& bytes) {
  const std::string path = ScratchFile("trace.txt", bytes);
  ExpectOnlyInputErrors([&] { ReadIlc20Trace(path, Ilc20StartTime(path), Ilc20Options()); });
  ExpectOnlyInputErrors([&] { ReadIlc20Trace(path, 0, Ilc20Options()); });
}

// The WiFi and LTE CSV readers.
inline void RadioCsv(const std::string& bytes) {
  const std::string path = ScratchFile("radio.csv", bytes);
  ExpectOnlyInputErrors([&] { ReadWifiCsv(path, RadioCsvOptions()); });
  ExpectOnlyInputErrors([&] { ReadLteCsv(path, RadioCsvOptions()); });
}

// The strict YAML reader: a config (parse section, the deepest) and a bare document.
inline void Yaml(const std::string& bytes) {
  ExpectOnlyInputErrors([&] {
    ParseOptions options;
    LoadConfigSectionFromString(bytes, "fuzz.yaml", "parse",
                                [&](FieldVisitor& v) { options.Visit(v); });
    try {
      options.Check();
    } catch (const OptionError& e) {
      ThrowOptionError("fuzz.yaml", "parse", e);  // As LoadOptions does for a stage.
    }
  });
  ExpectOnlyInputErrors([&] { ExtractSectionYaml(ScratchFile("c.yaml", bytes), "parse"); });
  ExpectOnlyInputErrors([&] {
    const YAML::Node root = LoadStrictYaml(bytes, "fuzz.yaml");
    StrictMap m(root, "fuzz.yaml", "");
    m.Number("n", 0.0);
    m.Int("i", 0);
    m.String("s", "");
    m.Finish();
  });
}

}  // namespace fuzz
}  // namespace rs
