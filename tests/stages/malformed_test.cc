// The malformed-input corpus: each case corrupts one input of one stage executable (rs-*),
// runs it, and checks the contract of DEVELOPERS.md: exit code 2, exactly one error line on
// stderr naming the file (with line or field), and no existing output touched (the output
// paths hold sentinel files before the run; they must keep their bytes and no file may
// appear beside them).
//
// Valid inputs come from the stages themselves, once per run: rs-simulate on a tiny world,
// rs-parse, rs-train and rs-lidar-odometry; a small CARMEN log is written here.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::string kBin = std::string(RS_BINARY_DIR) + "/bin/";
const std::string kRoot = std::string(RS_BINARY_DIR) + "/test_scratch/malformed";
const std::string kBase = kRoot + "/base";

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void Write(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

struct RunResult {
  int code = -1;
  std::string err;
};

// Runs a shell command line with stderr captured.
RunResult Shell(const std::string& command, const std::string& err_path) {
  const int status = std::system((command + " >/dev/null 2>'" + err_path + "'").c_str());
  RunResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = Read(err_path);
  return r;
}

// The tiny world the valid inputs are simulated in: one room with a wall stub, one loop.
const char kWorld[] = R"(name: tiny
walls:
  items:
    - rect: [0, 0, 12, 8]
    - segment: [6, 0, 6, 1]
    - pillar: [3, 5, 0.4]
places: {A: [2, 2], B: [10, 2], C: [10, 6], D: [2, 6]}
route:
  speed_m_s: 0.5
  waypoints: [A, B, C, D, A, B, C]
wifi:
  devices:
    - {name: phone, period_s: 1.0, jitter_s: 0.1}
  aps:
    - {id: 1, position: [1, 1]}
    - {id: 2, position: [11, 7]}
    - {id: 3, position: [6, 7]}
    - {id: 4, position: [9, 1]}
lidar:
  rate_hz: 2
  fov_deg: 180
  beams: 181
  range_max_m: 15
)";

// A valid CARMEN log: ODOM at 20 Hz, FLASER (180 beams) at 5 Hz, in a 6 m wide corridor.
std::string CarmenLog() {
  std::ostringstream out;
  out << "# tiny CARMEN log\nPARAM robot_frontlaser_offset 0.1 nohost 0\n";
  for (int i = 0; i < 80; ++i) {
    const double t = 100.0 + 0.05 * i, x = 0.02 * i;
    out << "ODOM " << x << " 0 0 0.4 0 0 " << t << " host " << t << "\n";
    if (i % 4 == 3) {
      out << "FLASER 180";
      for (int k = 0; k < 180; ++k) out << " " << 3.0 + 0.01 * (k % 17);
      out << " " << x + 0.1 << " 0 0 " << x << " 0 0 " << t + 0.01 << " host " << t << "\n";
    }
  }
  return out.str();
}

// A WiFi CSV (radio_csv reader) for the CARMEN log: timestamps in ms.
const char kWifiCsv[] =
    "timestamp,BSSID,SSID,level,frequency\n"
    "100500,AA:BB:CC:DD:EE:01,lab,-60,2437\n"
    "100500,AA:BB:CC:DD:EE:02,lab,-70,2437\n"
    "101500,AA:BB:CC:DD:EE:01,lab,-62,2437\n";

class Malformed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(kRoot);
    fs::create_directories(kBase);
    Write(kBase + "/world.yaml", kWorld);
    Write(kBase + "/carmen.log", CarmenLog());
    Write(kBase + "/wifi_extra.csv", kWifiCsv);
    Write(kBase + "/carmen.yaml", "parse:\n  format: carmen\n");
    Write(kBase + "/carmen_csv.yaml",
          "parse:\n  format: carmen\n  radio_csv:\n    wifi_files: [wifi_extra.csv]\n");
    const std::string b = kBase;
    const std::vector<std::string> steps = {
        kBin + "rs-simulate --world " + b + "/world.yaml --out " + b + "/campaign",
        kBin + "rs-parse --campaign " + b + "/campaign --out " + b + "/parsed",
        kBin + "rs-train --fingerprints " + b + "/parsed/fingerprints.json --odometry " + b +
            "/parsed/odometry.json --technology wifi --out " + b + "/model.json",
        kBin + "rs-lidar-odometry --scans " + b + "/parsed/scans.json --points " + b +
            "/parsed/scans.ply --odometry " + b + "/parsed/odometry.json --out-constraints " + b +
            "/icp.json --out-keyframes " + b + "/keyframes.json",
        kBin + "rs-parse --campaign " + b + "/carmen.log --config " + b +
            "/carmen_csv.yaml --out " + b + "/carmen_parsed",
    };
    for (const std::string& step : steps) {
      const RunResult r = Shell(step, kBase + "/setup.err");
      if (r.code != 0) {
        setup_error_ = step + " exited " + std::to_string(r.code) + ": " + r.err;
        return;
      }
    }
  }
  void SetUp() override {
    if (!setup_error_.empty()) FAIL() << "valid inputs: " << setup_error_;
  }
  static std::string setup_error_;
};
std::string Malformed::setup_error_;

// One corruption. `args` is the stage's command line, with {d} the case directory (a copy of
// the valid inputs) and {o} its output directory; `outputs` lists the output paths (under {o})
// that hold sentinels; `mutate` corrupts the copy; `expect` must appear in the error line.
struct Case {
  std::string name;
  std::string stage;
  std::string args;
  std::vector<std::string> outputs;
  std::function<void(const std::string& d)> mutate;
  std::vector<std::string> expect;
};

std::string Expand(std::string s, const std::string& d) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{d}", d},
                                   std::pair<std::string, std::string>{"{o}", d + "/out"}}) {
    for (size_t p = s.find(key); p != std::string::npos; p = s.find(key, p + value.size())) {
      s.replace(p, key.size(), value);
    }
  }
  return s;
}

// Mutations of a file in the case directory.
std::function<void(const std::string&)> Replace(const std::string& file, const std::string& re,
                                                const std::string& with) {
  return [=](const std::string& d) {
    const std::string text = Read(d + "/" + file);
    const std::string out =
        std::regex_replace(text, std::regex(re), with, std::regex_constants::format_first_only);
    ASSERT_TRUE(out != text) << "pattern " << re << " not found in " << file;
    Write(d + "/" + file, out);
  };
}
// Empties the JSON list of `key` (bracket matching: std::regex recurses per character).
std::function<void(const std::string&)> EmptyList(const std::string& file, const std::string& key) {
  return [=](const std::string& d) {
    std::string text = Read(d + "/" + file);
    const std::string open = "\"" + key + "\":";
    const size_t begin = text.find(open);
    ASSERT_NE(begin, std::string::npos) << key << " not in " << file;
    size_t end = text.find('[', begin) + 1;
    for (int depth = 1; depth > 0 && end < text.size(); ++end) {
      depth += text[end] == '[' ? 1 : text[end] == ']' ? -1 : 0;
    }
    text.replace(begin, end - begin, open + "[]");
    Write(d + "/" + file, text);
  };
}
std::function<void(const std::string&)> Set(const std::string& file, const std::string& text) {
  return [=](const std::string& d) { Write(d + "/" + file, text); };
}
std::function<void(const std::string&)> Append(const std::string& file, const std::string& text) {
  return [=](const std::string& d) { Write(d + "/" + file, Read(d + "/" + file) + text); };
}
// Cuts the last `bytes` bytes off a file.
std::function<void(const std::string&)> Truncate(const std::string& file, size_t bytes) {
  return [=](const std::string& d) {
    const std::string text = Read(d + "/" + file);
    ASSERT_GT(text.size(), bytes) << file;
    Write(d + "/" + file, text.substr(0, text.size() - bytes));
  };
}
std::function<void(const std::string&)> Nothing() {
  return [](const std::string&) {};
}

// Arguments of the stages on the valid inputs of the case directory.
const std::string kParseNative = "--campaign {d}/campaign --out {o}";
const std::string kParseCarmen = "--campaign {d}/carmen.log --config {d}/carmen.yaml --out {o}";
const std::string kTrain =
    "--fingerprints {d}/parsed/fingerprints.json --odometry {d}/parsed/odometry.json "
    "--technology wifi --out {o}/model.json";
const std::string kRadioLoops =
    "--fingerprints {d}/parsed/fingerprints.json --odometry {d}/parsed/odometry.json "
    "--model {d}/model.json --technology wifi --out {o}/loops.json";
const std::string kOptimize =
    "--odometry {d}/parsed/odometry.json --constraints {d}/icp.json --out {o}/traj.json";
const std::string kLidarOdometry =
    "--scans {d}/parsed/scans.json --points {d}/parsed/scans.ply --odometry "
    "{d}/parsed/odometry.json --out-constraints {o}/icp.json --out-keyframes {o}/keyframes.json";
const std::string kLidarLoops =
    "--scans {d}/parsed/scans.json --points {d}/parsed/scans.ply --keyframes {d}/keyframes.json "
    "--trajectory {d}/parsed/ground_truth.json --odometry {d}/parsed/odometry.json "
    "--out {o}/loops.json";
const std::string kRasterize =
    "--scans {d}/parsed/scans.json --points {d}/parsed/scans.ply --keyframes {d}/keyframes.json "
    "--trajectory {d}/parsed/ground_truth.json --out-dir {o}";
const std::string kEvaluate =
    "--ground-truth {d}/parsed/ground_truth.json --campaign-summary {d}/parsed/campaign.json "
    "--trajectory odometry={d}/parsed/odometry.json --out-metrics {o}/metrics.json "
    "--out-table {o}/table.md --out-plot {o}/overlay.png";
const std::string kRadioMap =
    "--fingerprints {d}/parsed/fingerprints.json --trajectory {d}/parsed/ground_truth.json "
    "--model {d}/model.json --technology wifi --out-json {o}/map.json --out-csv {o}/map.csv";
const std::string kSimulate = "--world {d}/world.yaml --out {o}";
const std::string kSynthesize = "--parsed-in {d}/parsed --out {o}";

const std::vector<std::string> kParseOut = {"odometry.json", "odometry.bin", "fingerprints.json",
                                            "scans.json"};
// The stages that the Makefile gives the binary odometry.
const std::string kTrainBin =
    "--fingerprints {d}/parsed/fingerprints.json --odometry {d}/parsed/odometry.bin "
    "--technology wifi --out {o}/model.json";
const std::string kRadioLoopsBin =
    "--fingerprints {d}/parsed/fingerprints.json --odometry {d}/parsed/odometry.bin "
    "--model {d}/model.json --technology wifi --out {o}/loops.json";
const std::string kOptimizeBin =
    "--odometry {d}/parsed/odometry.bin --constraints {d}/icp.json --out {o}/traj.json";
const std::vector<std::string> kLidarOut = {"icp.json", "keyframes.json"};
const std::vector<std::string> kEvalOut = {"metrics.json", "table.md", "overlay.png"};
const std::vector<std::string> kMapOut = {"map.json", "map.csv"};

std::vector<Case> Cases() {
  const std::string utf8_bad = "\xff\xfe bad";
  std::vector<Case> c = {
      // ---- rs-parse, native campaign
      {"campaign_yaml_duplicate_key",
       "rs-parse",
       kParseNative,
       kParseOut,
       Append("campaign/campaign.yaml", "name: again\n"),
       {"campaign.yaml:", "appears twice"}},
      {"campaign_yaml_unknown_key",
       "rs-parse",
       kParseNative,
       kParseOut,
       Append("campaign/campaign.yaml", "colour: red\n"),
       {"campaign.yaml:", "unknown key"}},
      {"campaign_yaml_session_start",
       "rs-parse",
       kParseNative,
       kParseOut,
       Append("campaign/campaign.yaml", "sessions:\n  - {name: a}\n  - {name: b, start_s: -7}\n"),
       {"campaign.yaml:", "sessions[1].start_s", "not the time of an odometry pose"}},
      {"campaign_yaml_session_name_twice",
       "rs-parse",
       kParseNative,
       kParseOut,
       Append("campaign/campaign.yaml", "sessions:\n  - {name: a}\n  - {name: a, start_s: 9}\n"),
       {"campaign.yaml:", "sessions[1].name", "given twice"}},
      {"campaign_list_missing_campaign",
       "rs-parse",
       "--campaign-list {d}/list.txt --out {o}",
       kParseOut,
       Set("list.txt", "# runs\ncampaign\nno-such-run\n"),
       {"list.txt:3", "no-such-run", "no such campaign"}},
      {"campaign_yaml_version",
       "rs-parse",
       kParseNative,
       kParseOut,
       Replace("campaign/campaign.yaml", "format_version: 1", "format_version: 2"),
       {"campaign.yaml:", "format_version"}},
      {"campaign_yaml_not_utf8",
       "rs-parse",
       kParseNative,
       kParseOut,
       Append("campaign/campaign.yaml", "# " + utf8_bad + "\n"),
       {"campaign.yaml:", "not UTF-8"}},
      {"campaign_yaml_syntax",
       "rs-parse",
       kParseNative,
       kParseOut,
       Append("campaign/campaign.yaml", "extra: [unclosed\n"),
       {"campaign.yaml:", "YAML syntax"}},
      {"campaign_missing",
       "rs-parse",
       "--campaign {d}/nothing --out {o}",
       kParseOut,
       Nothing(),
       {"nothing/campaign.yaml", "missing"}},
      {"odometry_header_only",
       "rs-parse",
       kParseNative,
       kParseOut,
       Set("campaign/odometry.csv", "t_s,x_m,y_m,theta_rad\n"),
       {"odometry.csv", "no poses"}},
      {"odometry_bad_number",
       "rs-parse",
       kParseNative,
       kParseOut,
       Replace("campaign/odometry.csv", "\n[0-9.]+,", "\nabc,"),
       {"odometry.csv:2", "t_s"}},
      {"odometry_not_utf8",
       "rs-parse",
       kParseNative,
       kParseOut,
       Replace("campaign/odometry.csv", "\n([^\n]*)\n([^\n]*)\n", "\n$1\n" + utf8_bad + "\n"),
       {"odometry.csv:3", "not UTF-8"}},
      {"odometry_time_decreases",
       "rs-parse",
       kParseNative,
       kParseOut,
       Replace("campaign/odometry.csv", "\n([^\n]*)\n", "\n$1\n0.000,0,0,0\n"),
       {"odometry.csv:3", "does not increase"}},
      {"odometry_wrong_header",
       "rs-parse",
       kParseNative,
       kParseOut,
       Replace("campaign/odometry.csv", "t_s,x_m", "time,x_m"),
       {"odometry.csv:1", "header"}},
      {"wifi_rss_positive",
       "rs-parse",
       kParseNative,
       kParseOut,
       Replace("campaign/wifi.csv", ",-[0-9.]+,2437", ",5.0,2437"),
       {"wifi.csv:2", "outside [-160, 0]"}},
      {"wifi_device_not_utf8",
       "rs-parse",
       kParseNative,
       kParseOut,
       Replace("campaign/wifi.csv", ",phone,", ",ph\xe9one,"),
       {"wifi.csv:2", "not UTF-8"}},
      {"wifi_too_few_fields",
       "rs-parse",
       kParseNative,
       kParseOut,
       Append("campaign/wifi.csv", "1.0,phone\n"),
       {"wifi.csv:", "fields"}},
      {"lidar_beam_count_mismatch",
       "rs-parse",
       kParseNative,
       kParseOut,
       Replace("campaign/lidar.txt", " 181 ", " 182 "),
       {"lidar.txt:", "ranges"}},
      {"lidar_beam_count_huge",
       "rs-parse",
       kParseNative,
       kParseOut,
       Replace("campaign/lidar.txt", " 181 ", " 2000000000 "),
       {"lidar.txt:", "beam count"}},
      {"lidar_negative_range",
       "rs-parse",
       kParseNative,
       kParseOut,
       Replace("campaign/lidar.txt", " 181 [0-9.]+ ", " 181 -1.5 "),
       {"lidar.txt:", "range 0"}},
      {"lidar_binary",
       "rs-parse",
       kParseNative,
       kParseOut,
       Set("campaign/lidar.txt", std::string("\x7f"
                                             "ELF\x02\x01\x01\0\0\0\xff\xee",
                                             13)),
       {"lidar.txt:1", "not UTF-8"}},
      // ---- rs-parse, config and command line
      {"config_duplicate_key",
       "rs-parse",
       "--campaign {d}/campaign --config {d}/c.yaml --out {o}",
       kParseOut,
       Set("c.yaml", "parse:\n  lidar_stride: 1\n  min_rss_dbm: -90\n  lidar_stride: 2\n"),
       {"c.yaml:4", "'lidar_stride' appears twice"}},
      {"config_is_directory",
       "rs-parse",
       "--campaign {d}/campaign --config {d}/campaign --out {o}",
       kParseOut,
       Nothing(),
       {"campaign", "is a directory"}},
      {"config_unknown_section",
       "rs-parse",
       "--campaign {d}/campaign --config {d}/c.yaml --out {o}",
       kParseOut,
       Set("c.yaml", "parse: {}\nparsing: {}\n"),
       {"c.yaml:2", "unknown section 'parsing'"}},
      {"config_wrong_type",
       "rs-parse",
       "--campaign {d}/campaign --config {d}/c.yaml --out {o}",
       kParseOut,
       Set("c.yaml", "parse:\n  lidar_stride: two\n"),
       {"c.yaml:2", "parse.lidar_stride: expected an integer"}},
      {"config_out_of_range",
       "rs-parse",
       "--campaign {d}/campaign --config {d}/c.yaml --out {o}",
       kParseOut,
       Set("c.yaml", "parse:\n  lidar_stride: 0\n"),
       {"c.yaml", "parse.lidar_stride"}},
      {"config_not_utf8",
       "rs-parse",
       "--campaign {d}/campaign --config {d}/c.yaml --out {o}",
       kParseOut,
       Set("c.yaml", "parse:\n  format: native\n  # " + utf8_bad + "\n"),
       {"c.yaml:3", "not UTF-8"}},
      {"config_bad_timestamps",
       "rs-parse",
       "--campaign {d}/carmen.log --config {d}/c.yaml --out {o}",
       kParseOut,
       Set("c.yaml", "parse:\n  format: carmen\n  carmen: {timestamps: sometimes}\n"),
       {"c.yaml", "parse.carmen.timestamps"}},
      {"config_number_overflow",
       "rs-parse",
       "--campaign {d}/campaign --config {d}/c.yaml --out {o}",
       kParseOut,
       Set("c.yaml", "parse:\n  min_rss_dbm: -1e999\n"),
       {"c.yaml:2", "parse.min_rss_dbm"}},
      {"flag_repeated",
       "rs-parse",
       "--campaign {d}/campaign --out {o} --out {d}/elsewhere",
       kParseOut,
       Nothing(),
       {"--out given twice"}},
      {"flag_not_utf8",
       "rs-parse",
       "--campaign {d}/campaign --out {o}/n\xe9w",
       kParseOut,
       Nothing(),
       {"--out", "not UTF-8"}},
      {"flag_unknown",
       "rs-parse",
       "--campaign {d}/campaign --out {o} --outt x",
       kParseOut,
       Nothing(),
       {"unknown argument '--outt'"}},
      // ---- rs-parse, CARMEN logs and radio CSV
      {"carmen_empty",
       "rs-parse",
       kParseCarmen,
       kParseOut,
       Set("carmen.log", ""),
       {"carmen.log", "no odometry poses"}},
      {"carmen_binary",
       "rs-parse",
       kParseCarmen,
       kParseOut,
       Set("carmen.log", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\xff\xd8", 18)),
       {"carmen.log:1", "not UTF-8"}},
      {"carmen_flaser_count_negative",
       "rs-parse",
       kParseCarmen,
       kParseOut,
       Replace("carmen.log", "FLASER 180", "FLASER -1"),
       {"carmen.log:", "'n'", "not a count"}},
      {"carmen_flaser_count_huge",
       "rs-parse",
       kParseCarmen,
       kParseOut,
       Replace("carmen.log", "FLASER 180", "FLASER 99999999999"),
       {"carmen.log:", "not a count"}},
      {"carmen_flaser_short",
       "rs-parse",
       kParseCarmen,
       kParseOut,
       Replace("carmen.log", "FLASER 180", "FLASER 190"),
       {"carmen.log:", "expected at least"}},
      {"carmen_odom_not_number",
       "rs-parse",
       kParseCarmen,
       kParseOut,
       Replace("carmen.log", "\nODOM [0-9.e-]+ ", "\nODOM abc "),
       {"carmen.log:3", "'x'"}},
      {"carmen_negative_range",
       "rs-parse",
       kParseCarmen,
       kParseOut,
       Replace("carmen.log", "FLASER 180 3", "FLASER 180 -3"),
       {"carmen.log:", "negative"}},
      {"carmen_subnormal_time_log_clock",
       "rs-parse",
       "--campaign {d}/carmen.log --config {d}/c.yaml --out {o}",
       kParseOut,
       [](const std::string& d) {
         Write(d + "/c.yaml", "parse:\n  format: carmen\n  carmen: {timestamps: log}\n");
         Replace("carmen.log", "0 0 0.4 0 0 100.05 ", "0 0 0.4 0 0 4.9e-324 ")(d);
       },
       {"carmen.log:4", "subnormal"}},
      {"carmen_useless_clock_log_mode_drops",
       "rs-parse",
       "--campaign {d}/carmen.log --config {d}/c.yaml --out {o}",
       kParseOut,
       [](const std::string& d) {
         Write(d + "/c.yaml", "parse:\n  format: carmen\n  carmen: {timestamps: log}\n");
         // Every time printed to 2 significant digits: a few distinct values.
         std::string log = Read(d + "/carmen.log");
         log = std::regex_replace(log, std::regex(" 10[0-9]\\.[0-9]+ host"), " 1.0e+02 host");
         Write(d + "/carmen.log", log);
       },
       {"carmen.log", "max_dropped_share"}},
      {"carmen_truncated_gzip",
       "rs-parse",
       "--campaign {d}/c.log.gz --config {d}/carmen.yaml --out {o}",
       kParseOut,
       [](const std::string& d) {
         ASSERT_EQ(
             std::system(
                 ("gzip -c '" + d + "/carmen.log' | head -c 900 > '" + d + "/c.log.gz'").c_str()),
             0);
       },
       {"c.log.gz", "decompress"}},
      {"radio_csv_level_positive",
       "rs-parse",
       "--campaign {d}/carmen.log --config {d}/carmen_csv.yaml --out {o}",
       kParseOut,
       Replace("wifi_extra.csv", ",-70,", ",7,"),
       {"wifi_extra.csv:3", "level"}},
      {"radio_csv_bad_bssid",
       "rs-parse",
       "--campaign {d}/carmen.log --config {d}/carmen_csv.yaml --out {o}",
       kParseOut,
       Replace("wifi_extra.csv", "AA:BB:CC:DD:EE:02", "AA:BB:CC:DD:EE"),
       {"wifi_extra.csv:3", "BSSID"}},
      {"radio_csv_ssid_not_utf8",
       "rs-parse",
       "--campaign {d}/carmen.log --config {d}/carmen_csv.yaml --out {o}",
       kParseOut,
       Replace("wifi_extra.csv", ",lab,-62",
               ",l\xe4"
               "b,-62"),
       {"wifi_extra.csv:4", "not UTF-8"}},
      {"radio_csv_missing_column",
       "rs-parse",
       "--campaign {d}/carmen.log --config {d}/carmen_csv.yaml --out {o}",
       kParseOut,
       Replace("wifi_extra.csv", ",level,", ",lvl,"),
       {"wifi_extra.csv:1", "level"}},
      // ---- rs-train, rs-radio-loops, rs-radio-map: fingerprints, trajectories, model
      {"fingerprints_number_overflow",
       "rs-train",
       kTrain,
       {"model.json"},
       Replace("parsed/fingerprints.json", "\"t_s\":[0-9.e+-]+", "\"t_s\":1e999"),
       {"fingerprints.json", "invalid JSON"}},
      {"fingerprints_rss_positive",
       "rs-train",
       kTrain,
       {"model.json"},
       Replace("parsed/fingerprints.json", "(\"rss_dbm\":\\{\"[^\"]+\"):-?[0-9.e+-]+", "$1:12"),
       {"fingerprints.json", "scans[0].rss_dbm.", "outside [-160, 0]"}},
      {"fingerprints_truncated",
       "rs-train",
       kTrain,
       {"model.json"},
       [](const std::string& d) {
         const std::string p = d + "/parsed/fingerprints.json";
         Write(p, Read(p).substr(0, 200));
       },
       {"fingerprints.json:1", "invalid JSON"}},
      {"fingerprints_string_not_utf8",
       "rs-train",
       kTrain,
       {"model.json"},
       Replace("parsed/fingerprints.json", "\"device\":\"phone\"", "\"device\":\"ph\xe9one\""),
       {"fingerprints.json:1", "invalid JSON"}},
      {"fingerprints_wrong_schema",
       "rs-train",
       kTrain,
       {"model.json"},
       Replace("parsed/fingerprints.json", "radioslam.fingerprints", "radioslam.trajectory"),
       {"fingerprints.json", "schema"}},
      {"fingerprints_future_version",
       "rs-train",
       kTrain,
       {"model.json"},
       Replace("parsed/fingerprints.json", "\"schema_version\":1", "\"schema_version\":99"),
       {"fingerprints.json", "schema_version"}},
      {"fingerprints_bad_technology",
       "rs-train",
       kTrain,
       {"model.json"},
       Replace("parsed/fingerprints.json", "\"technology\":\"wifi\"", "\"technology\":\"bt\""),
       {"fingerprints.json", "scans[0].technology"}},
      {"odometry_json_empty_poses",
       "rs-train",
       kTrain,
       {"model.json"},
       EmptyList("parsed/odometry.json", "poses"),
       {"odometry.json", "poses: empty"}},
      {"odometry_json_short_pose",
       "rs-train",
       kTrain,
       {"model.json"},
       Replace("parsed/odometry.json", "\"poses\":\\[\\[([^,\\]]+),[^,\\]]+,", "\"poses\":[[$1,"),
       {"odometry.json", "poses[0]"}},
      {"odometry_json_session_names_count",
       "rs-train",
       kTrain,
       {"model.json"},
       Replace("parsed/odometry.json",
               "\"poses\":", "\"session_names\": [\"a\", \"b\"], \"poses\":"),
       {"odometry.json", "session_names: 2 names, expected 1"}},
      {"odometry_json_time_decreases",
       "rs-train",
       kTrain,
       {"model.json"},
       Replace("parsed/odometry.json", "\\],\\[[0-9.e+-]+,", "],[-5.0,"),
       {"odometry.json", "poses[1]", "does not increase"}},
      {"odometry_json_directory",
       "rs-train",
       "--fingerprints {d}/parsed/fingerprints.json --odometry {d}/parsed --technology wifi "
       "--out {o}/model.json",
       {"model.json"},
       Nothing(),
       {"parsed", "is a directory"}},
      {"odometry_bin_truncated",
       "rs-train",
       kTrainBin,
       {"model.json"},
       Truncate("parsed/odometry.bin", 5),
       {"odometry.bin", "truncated file"}},
      {"odometry_bin_future_version",
       "rs-radio-loops",
       kRadioLoopsBin,
       {"loops.json"},
       Replace("parsed/odometry.bin", "\"schema_version\":1", "\"schema_version\":9"),
       {"odometry.bin", "schema_version: 9"}},
      {"odometry_bin_header_cut",
       "rs-optimize",
       kOptimizeBin,
       {"traj.json"},
       Set("parsed/odometry.bin", "radioslam.binary\n{\"schema\":\"radioslam.traj"),
       {"odometry.bin", "the header line has no end"}},
      {"odometry_bin_wrong_record",
       "rs-optimize",
       kOptimizeBin,
       {"traj.json"},
       Replace("parsed/odometry.bin", "float64 little-endian", "float32 little-endian"),
       {"odometry.bin", "record: expected"}},
      {"train_config_duplicate",
       "rs-train",
       kTrain + " --config {d}/c.yaml",
       {"model.json"},
       Set("c.yaml", "train:\n  technology: wifi\ntrain:\n  technology: lte\n"),
       {"c.yaml:3", "'train' appears twice"}},
      {"model_number_overflow",
       "rs-radio-loops",
       kRadioLoops,
       {"loops.json"},
       Replace("model.json", "\"bin_width\": [0-9.e+-]+", "\"bin_width\": 1e999"),
       {"model.json", "invalid JSON"}},
      {"model_empty_lookup",
       "rs-radio-loops",
       kRadioLoops,
       {"loops.json"},
       EmptyList("model.json", "lookup"),
       {"model.json", "lookup"}},
      {"model_wrong_technology",
       "rs-radio-loops",
       "--fingerprints {d}/parsed/fingerprints.json --odometry {d}/parsed/odometry.json "
       "--model {d}/model.json --technology lte --out {o}/loops.json",
       {"loops.json"},
       Nothing(),
       {"model.json", "technology: the model is for wifi, the stage runs on lte"}},
      {"technology_flag_unknown_radio_loops",
       "rs-radio-loops",
       "--fingerprints {d}/parsed/fingerprints.json --odometry {d}/parsed/odometry.json "
       "--model {d}/model.json --technology lte5g --out {o}/loops.json",
       {"loops.json"},
       Nothing(),
       {"--technology", "'lte5g' is not wifi or lte"}},
      {"radio_map_model_wrong_technology",
       "rs-radio-map",
       "--fingerprints {d}/parsed/fingerprints.json --trajectory {d}/parsed/ground_truth.json "
       "--model {d}/model.json --technology lte --out-json {o}/map.json --out-csv {o}/map.csv",
       kMapOut,
       Nothing(),
       {"model.json", "technology: the model is for wifi, the stage runs on lte"}},
      {"technology_flag_unknown_train",
       "rs-train",
       "--fingerprints {d}/parsed/fingerprints.json --odometry {d}/parsed/odometry.json "
       "--technology fused --out {o}/model.json",
       {"model.json"},
       Nothing(),
       {"--technology", "'fused' is not wifi or lte"}},
      {"technology_flag_unknown_radio_map",
       "rs-radio-map",
       "--fingerprints {d}/parsed/fingerprints.json --trajectory {d}/parsed/ground_truth.json "
       "--model {d}/model.json --technology WiFi --out-json {o}/map.json --out-csv {o}/map.csv",
       kMapOut,
       Nothing(),
       {"--technology", "'WiFi' is not wifi or lte"}},
      {"radio_map_rss_positive",
       "rs-radio-map",
       kRadioMap,
       kMapOut,
       Replace("parsed/fingerprints.json", "(\"rss_dbm\":\\{\"[^\"]+\"):-?[0-9.e+-]+", "$1:1"),
       {"fingerprints.json", "outside [-160, 0]"}},
      // ---- rs-optimize: constraints
      {"constraints_number_overflow",
       "rs-optimize",
       kOptimize,
       {"traj.json"},
       Replace("icp.json", "\"t_i_s\":[0-9.e+-]+", "\"t_i_s\":-1e999"),
       {"icp.json", "invalid JSON"}},
      {"constraints_information_short",
       "rs-optimize",
       kOptimize,
       {"traj.json"},
       Replace("icp.json", "\"information\":\\[[^,\\]]+,", "\"information\":["),
       {"icp.json", "information"}},
      {"constraints_missing_time",
       "rs-optimize",
       kOptimize,
       {"traj.json"},
       Replace("icp.json", "\"t_j_s\":", "\"t_k_s\":"),
       {"icp.json", "t_j_s: missing"}},
      {"optimize_bad_section",
       "rs-optimize",
       kOptimize + " --section rasterize",
       {"traj.json"},
       Nothing(),
       {"section"}},
      // ---- LiDAR stages: scans JSON/PLY, keyframes
      {"scans_first_point_negative",
       "rs-lidar-odometry",
       kLidarOdometry,
       kLidarOut,
       Replace("parsed/scans.json", "\"first_point\":[0-9]+", "\"first_point\":-1"),
       {"scans.json", "scans[0].first_point", "outside"}},
      {"scans_first_point_huge",
       "rs-lidar-odometry",
       kLidarOdometry,
       kLidarOut,
       Replace("parsed/scans.json", "\"first_point\":[0-9]+", "\"first_point\":1e30"),
       {"scans.json", "first_point", "outside"}},
      {"scans_num_points_fraction",
       "rs-lidar-odometry",
       kLidarOdometry,
       kLidarOut,
       Replace("parsed/scans.json", "\"num_points\":[0-9]+,\"range_max_m\"",
               "\"num_points\":2.5,\"range_max_m\""),
       {"scans.json", "scans[0].num_points", "not an integer"}},
      {"scans_num_beams_huge",
       "rs-lidar-odometry",
       kLidarOdometry,
       kLidarOut,
       Replace("parsed/scans.json", "\"num_beams\":[0-9]+", "\"num_beams\":2000000000"),
       {"scans.json", "num_beams", "outside"}},
      {"scans_empty_list",
       "rs-lidar-odometry",
       kLidarOdometry,
       kLidarOut,
       EmptyList("parsed/scans.json", "scans"),
       {"scans.json", "empty"}},
      {"scans_number_overflow",
       "rs-lidar-odometry",
       kLidarOdometry,
       kLidarOut,
       Replace("parsed/scans.json", "\"range_max_m\":[0-9.e+-]+", "\"range_max_m\":1e999"),
       {"scans.json", "invalid JSON"}},
      {"ply_vertex_count_wraps",
       "rs-lidar-odometry",
       kLidarOdometry,
       kLidarOut,
       Replace("parsed/scans.ply", "element vertex [0-9]+", "element vertex 9223372036854775807"),
       {"scans.ply:5", "element vertex", "not a count"}},
      {"ply_vertex_count_text",
       "rs-lidar-odometry",
       kLidarOdometry,
       kLidarOut,
       Replace("parsed/scans.ply", "element vertex [0-9]+", "element vertex many"),
       {"scans.ply:5", "element vertex"}},
      {"ply_truncated_body",
       "rs-lidar-odometry",
       kLidarOdometry,
       kLidarOut,
       [](const std::string& d) {
         const std::string p = d + "/parsed/scans.ply";
         const std::string text = Read(p);
         Write(p, text.substr(0, text.size() - 7));
       },
       {"scans.ply", "body holds"}},
      {"ply_not_ply",
       "rs-lidar-odometry",
       kLidarOdometry,
       kLidarOut,
       Set("parsed/scans.ply", "solid cube\nendsolid\n"),
       {"scans.ply:1", "not a PLY"}},
      {"ply_wrong_properties",
       "rs-lidar-odometry",
       kLidarOdometry,
       kLidarOut,
       Replace("parsed/scans.ply", "property ushort beam",
               "property ushort beam\nproperty float w"),
       {"scans.ply", "properties"}},
      {"keyframes_scan_index_2_31",
       "rs-lidar-loops",
       kLidarLoops,
       {"loops.json"},
       Replace("keyframes.json", "\"scan_index\":[0-9]+", "\"scan_index\":2147483648"),
       {"keyframes.json", "keyframes[0].scan_index", "outside"}},
      {"keyframes_scan_index_3e9",
       "rs-rasterize",
       kRasterize,
       {"map.pgm", "map.yaml"},
       Replace("keyframes.json", "\"scan_index\":[0-9]+", "\"scan_index\":3000000000"),
       {"keyframes.json", "keyframes[0].scan_index", "outside"}},
      {"keyframes_scan_index_fraction",
       "rs-lidar-loops",
       kLidarLoops,
       {"loops.json"},
       Replace("keyframes.json", "\"scan_index\":[0-9]+", "\"scan_index\":0.5"),
       {"keyframes.json", "scan_index", "not an integer"}},
      {"keyframes_scan_index_beyond",
       "rs-lidar-loops",
       kLidarLoops,
       {"loops.json"},
       Replace("keyframes.json", "\"scan_index\":[0-9]+", "\"scan_index\":100000"),
       {"keyframes.json", "scan_index", "beyond"}},
      {"keyframes_empty",
       "rs-lidar-loops",
       kLidarLoops,
       {"loops.json"},
       EmptyList("keyframes.json", "keyframes"),
       {"keyframes.json", "keyframes: empty"}},
      {"lidar_loops_radio_flag_unknown",
       "rs-lidar-loops",
       kLidarLoops + " --radio maybe",
       {"loops.json"},
       Nothing(),
       {"--radio", "'maybe'", "expected used or none"}},
      {"keyframes_scan_prep_unknown_key",
       "rs-lidar-loops",
       kLidarLoops,
       {"loops.json"},
       Replace("keyframes.json", "\"scan_prep\":\\{(?=[^{}]*\\},\"schema\")",
               "\"scan_prep\":{\"bogus\":1,"),
       {"keyframes.json", "bogus"}},
      {"rasterize_pose_3km",
       "rs-rasterize",
       kRasterize,
       {"map.pgm", "map.yaml", "map.png"},
       Replace("parsed/ground_truth.json", "\"poses\":\\[\\[([^,\\]]+),[^,\\]]+,[^,\\]]+,",
               "\"poses\":[[$1,3000.0,3000.0,"),
       {"--trajectory", "max_cells"}},
      {"rasterize_pose_1e7",
       "rs-rasterize",
       kRasterize,
       {"map.pgm", "map.yaml", "map.png"},
       Replace("parsed/ground_truth.json", "\"poses\":\\[\\[([^,\\]]+),[^,\\]]+,",
               "\"poses\":[[$1,1e7,"),
       {"--trajectory", "max_cells"}},
      {"rasterize_bad_compare",
       "rs-rasterize",
       kRasterize + " --compare nonsense",
       {"map.pgm", "map.yaml"},
       Nothing(),
       {"--compare", "NAME=trajectory.json"}},
      {"rasterize_bad_walls",
       "rs-rasterize",
       kRasterize + " --walls {d}/campaign/walls.csv",
       {"map.pgm", "map.yaml"},
       Append("campaign/walls.csv", "1,2,x,4\n"),
       {"walls.csv:"}},
      // ---- rs-evaluate
      {"evaluate_summary_missing_field",
       "rs-evaluate",
       kEvaluate,
       kEvalOut,
       Replace("parsed/campaign.json", "\"duration_s\"", "\"duration\""),
       {"campaign.json", "duration_s: missing"}},
      {"evaluate_ground_truth_empty",
       "rs-evaluate",
       kEvaluate,
       kEvalOut,
       EmptyList("parsed/ground_truth.json", "poses"),
       {"ground_truth.json", "poses: empty"}},
      {"evaluate_repeated_output_flag",
       "rs-evaluate",
       kEvaluate + " --out-plot {o}/second.png",
       kEvalOut,
       Nothing(),
       {"--out-plot given twice"}},
      // ---- rs-simulate: world files
      {"world_duplicate_key",
       "rs-simulate",
       kSimulate,
       {"odometry.csv"},
       Append("world.yaml", "name: twice\n"),
       {"world.yaml:", "'name' appears twice"}},
      {"world_nested_duplicate_key",
       "rs-simulate",
       kSimulate,
       {"odometry.csv"},
       Replace("world.yaml", "  rate_hz: 2\n", "  rate_hz: 2\n  rate_hz: 4\n"),
       {"world.yaml:", "'rate_hz' appears twice"}},
      {"world_not_utf8",
       "rs-simulate",
       kSimulate,
       {"odometry.csv"},
       Replace("world.yaml", "name: tiny", "name: t\xefny"),
       {"world.yaml:1", "not UTF-8"}},
      {"world_beams_huge",
       "rs-simulate",
       kSimulate,
       {"odometry.csv"},
       Replace("world.yaml", "beams: 181", "beams: 2000000000"),
       {"world.yaml:", "beams"}},
      {"world_rate_huge",
       "rs-simulate",
       kSimulate,
       {"odometry.csv"},
       Replace("world.yaml", "speed_m_s: 0.5", "speed_m_s: 0.5\n  rate_hz: 1e9"),
       {"world.yaml:", "route.rate_hz"}},
      {"world_device_period_tiny",
       "rs-simulate",
       kSimulate,
       {"odometry.csv"},
       Replace("world.yaml", "period_s: 1.0", "period_s: 1e-9"),
       {"world.yaml:", "period_s"}},
      {"world_is_directory",
       "rs-simulate",
       "--world {d}/campaign --out {o}",
       {"odometry.csv"},
       Nothing(),
       {"campaign", "is a directory"}},
      // ---- rs-synthesize
      {"synthesize_scans_num_beams_huge",
       "rs-synthesize",
       kSynthesize,
       {"odometry.csv"},
       Replace("parsed/scans.json", "\"num_beams\":[0-9]+", "\"num_beams\":2000000000"),
       {"scans.json", "num_beams", "outside"}},
      // ---- rs-config
      {"config_tool_duplicate",
       "rs-config",
       "--in {d}/c.yaml --section parse --out {o}/p.yaml",
       {"p.yaml"},
       Set("c.yaml", "parse:\n  format: native\n  format: carmen\n"),
       {"c.yaml:3", "'format' appears twice"}},
  };
  return c;
}

// Every file below `dir` with its bytes.
std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = Read(e.path().string());
  }
  return out;
}

TEST(MalformedCorpus, HasAtLeast60Cases) { EXPECT_GE(Cases().size(), 60u); }

TEST_F(Malformed, EveryCaseExitsTwoWithOneClearMessageAndTouchesNoOutput) {
  std::set<std::string> names;
  for (const Case& k : Cases()) {
    SCOPED_TRACE(k.name);
    ASSERT_TRUE(names.insert(k.name).second) << "duplicate case name";
    const std::string d = kRoot + "/" + k.name;
    fs::remove_all(d);
    fs::create_directories(d);
    fs::copy(kBase, d, fs::copy_options::recursive);
    k.mutate(d);
    for (const std::string& o : k.outputs) Write(d + "/out/" + o, "sentinel " + o + "\n");
    const auto before = Snapshot(d + "/out");
    const RunResult r = Shell(kBin + k.stage + " " + Expand(k.args, d), d + "/stderr.txt");
    EXPECT_EQ(r.code, 2) << r.err;
    std::istringstream lines(r.err);
    std::string line, error_line;
    int errors = 0;
    while (std::getline(lines, line)) {
      if (line.find("error") != std::string::npos) {
        ++errors;
        error_line = line;
      }
    }
    EXPECT_EQ(errors, 1) << r.err;
    for (const std::string& e : k.expect) {
      EXPECT_NE(error_line.find(e), std::string::npos) << "'" << e << "' not in: " << r.err;
    }
    EXPECT_TRUE(Snapshot(d + "/out") == before) << "outputs touched";
  }
}

}  // namespace
