#include "pipeline/sim/synthesize.h"

#include <sys/stat.h>
#include <algorithm>
#include <cmath>
#include <random>

#include "pipeline/core/error.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"
#include "pipeline/sim/geometry.h"
#include "pipeline/sim/odometry.h"
#include "pipeline/sim/radio_model.h"

namespace rs {
namespace {

bool FileExists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

// Radio scans of one technology along the ground truth. The radio model schedules scans from
// t = 0, so it runs on the truth shifted to start at 0 (real logs use epoch times).
std::vector<RadioScan> RadioAlong(Technology tech, const RadioParams& params,
                                  const std::vector<sim::Transmitter>& transmitters,
                                  const sim::WallGrid& grid, const Trajectory& gt, uint64_t seed) {
  const double t0_s = gt.front().t_s;
  Trajectory shifted = gt;
  for (StampedPose& p : shifted) p.t_s -= t0_s;
  std::vector<RadioScan> scans =
      sim::SimulateRadio(tech, params, transmitters, grid, shifted, seed);
  for (RadioScan& s : scans) s.t_s += t0_s;
  return scans;
}

}  // namespace

OdometryParams SmallWorldDrift() {
  OdometryParams p;
  p.wheel_base_m = 0.5;
  p.left_scale = 1.010;
  p.right_scale = 1.011;
  p.wheel_noise_m_per_sqrt_m = 0.002;
  p.heading_bias_rad_s = 0.0006;
  p.heading_bias_walk_rad_s_per_sqrt_s = 0.000003;
  p.heading_noise_rad_per_sqrt_s = 0.001;
  return p;
}

void SynthesizeOptions::Visit(FieldVisitor& v) {
  v.Field("seed", &seed, "master random seed (>= 0)");
  v.Field("odometry", &odometry, "replace the odometry by simulated wheel odometry");
  v.Field("radio", &radio, "add WiFi/LTE scans of the radio world");
  v.Field("walls", &walls, "apply the radio world's wall losses");
  v.Field("ground_truth_rate_hz", &ground_truth_rate_hz,
          "resample the ground truth to this rate (Hz; real poses kept; 0 = as is)");
  v.Field("max_interpolation_gap_s", &max_interpolation_gap_s,
          "longer gaps between real poses are not interpolated (s)");
  v.Field("max_interpolation_step_m", &max_interpolation_step_m,
          "gaps between real poses farther apart are not interpolated (m)");
  v.BeginGroup("drift", "wheel odometry drift model (pipeline/sim/odometry.h)");
  v.Field("wheel_base_m", &drift.wheel_base_m, "wheel base (m)");
  v.Field("left_scale", &drift.left_scale, "left encoder distance / true distance");
  v.Field("right_scale", &drift.right_scale, "right encoder distance / true distance");
  v.Field("wheel_noise_m_per_sqrt_m", &drift.wheel_noise_m_per_sqrt_m,
          "wheel increment noise (m per sqrt(m))");
  v.Field("heading_bias_rad_s", &drift.heading_bias_rad_s, "constant heading bias (rad/s)");
  v.Field("heading_bias_walk_rad_s_per_sqrt_s", &drift.heading_bias_walk_rad_s_per_sqrt_s,
          "random walk of the heading bias (rad/s per sqrt(s))");
  v.Field("heading_noise_rad_per_sqrt_s", &drift.heading_noise_rad_per_sqrt_s,
          "white heading noise (rad per sqrt(s))");
  v.EndGroup();
}

void SynthesizeOptions::Check() const {
  Require(seed >= 0, "seed", "must be >= 0");
  Require(ground_truth_rate_hz >= 0.0 && ground_truth_rate_hz <= 1000.0, "ground_truth_rate_hz",
          "must be in [0, 1000]");
  Require(max_interpolation_gap_s > 0.0, "max_interpolation_gap_s", "must be > 0");
  Require(max_interpolation_step_m > 0.0, "max_interpolation_step_m", "must be > 0");
  Require(drift.wheel_base_m > 0.0, "drift.wheel_base_m", "must be > 0");
  Require(drift.left_scale > 0.0 && drift.right_scale > 0.0, "drift.left_scale",
          "wheel scales must be > 0");
  Require(drift.wheel_noise_m_per_sqrt_m >= 0.0 &&
              drift.heading_bias_walk_rad_s_per_sqrt_s >= 0.0 &&
              drift.heading_noise_rad_per_sqrt_s >= 0.0,
          "drift", "noise levels must be >= 0");
}

Trajectory ResampleTrajectory(const Trajectory& real, double rate_hz, double max_gap_s,
                              double max_step_m) {
  if (rate_hz <= 0.0 || real.size() < 2) return real;
  Trajectory out;
  const double t0_s = real.front().t_s;
  for (size_t k = 0; k + 1 < real.size(); ++k) {
    out.push_back(real[k]);
    const StampedPose &a = real[k], &b = real[k + 1];
    const double step_m =
        (b.world_from_robot.translation() - a.world_from_robot.translation()).norm();
    if (b.t_s - a.t_s > max_gap_s || step_m > max_step_m) continue;
    // Grid times strictly inside (a, b), 1 ms away from the real poses; the same geodesic
    // interpolation as InterpolateAt.
    for (long i = static_cast<long>(std::floor((a.t_s - t0_s) * rate_hz)) + 1;; ++i) {
      const double t = t0_s + i / rate_hz;
      if (t >= b.t_s - 1e-3) break;
      if (t <= a.t_s + 1e-3) continue;
      const double alpha = (t - a.t_s) / (b.t_s - a.t_s);
      out.push_back({t, Interpolate(a.world_from_robot, b.world_from_robot, alpha)});
    }
  }
  out.push_back(real.back());
  return out;
}

Campaign Synthesize(const Campaign& real, const SynthesizeOptions& options,
                    const World* radio_world, SynthesisSummary* summary) {
  options.Check();
  if (real.ground_truth.empty()) {
    throw InputError(real.name, 0, "ground_truth: empty; synthesis needs a real trajectory");
  }
  if (options.radio && radio_world == nullptr) {
    throw InputError(real.name, 0, "radio: requested without a radio world");
  }
  const uint64_t seed = static_cast<uint64_t>(options.seed);
  SynthesisSummary s;
  Campaign out = real;  // Scans, ground truth, mounting pose, walls and real radio kept as is.
  out.ground_truth =
      ResampleTrajectory(real.ground_truth, options.ground_truth_rate_hz,
                         options.max_interpolation_gap_s, options.max_interpolation_step_m);
  s.num_ground_truth_real = real.ground_truth.size();
  s.num_ground_truth_interpolated = out.ground_truth.size() - real.ground_truth.size();
  s.kept = {"ground_truth"};
  if (!real.scans.empty()) s.kept.push_back("scans");
  if (!real.radio.empty()) s.kept.push_back("radio");
  if (options.odometry) {
    // Same stream name as rs-simulate, so a simulated truth gives the simulator's odometry.
    std::mt19937_64 rng(sim::DeriveSeed(seed, "odometry"));
    out.odometry = sim::SimulateOdometry(out.ground_truth, options.drift, &rng);
    s.synthesized.push_back("odometry");
  } else if (!real.odometry.empty()) {
    s.kept.push_back("odometry");
  }
  if (options.radio) {
    const World& w = *radio_world;
    s.radio_world = w.name;
    const sim::WallGrid grid(options.walls ? w.walls : std::vector<Wall>{}, 1.0);
    const Trajectory& gt = out.ground_truth;
    if (!w.aps.empty() && !w.wifi.devices.empty()) {
      auto scans = RadioAlong(Technology::kWifi, w.wifi, sim::WifiTransmitters(w, seed), grid, gt,
                              sim::DeriveSeed(seed, "wifi-scans"));
      s.num_wifi_scans = scans.size();
      out.radio.insert(out.radio.end(), scans.begin(), scans.end());
      s.synthesized.push_back("wifi");
    }
    if (!w.cells.empty() && !w.lte.devices.empty()) {
      auto scans = RadioAlong(Technology::kLte, w.lte, sim::LteTransmitters(w, seed), grid, gt,
                              sim::DeriveSeed(seed, "lte-scans"));
      s.num_lte_scans = scans.size();
      out.radio.insert(out.radio.end(), scans.begin(), scans.end());
      s.synthesized.push_back("lte");
    }
    std::stable_sort(out.radio.begin(), out.radio.end(),
                     [](const RadioScan& a, const RadioScan& b) { return a.t_s < b.t_s; });
  }
  s.num_odometry = out.odometry.size();
  if (summary != nullptr) *summary = s;
  return out;
}

std::vector<std::string> ParsedCampaignFiles(const std::string& dir) {
  std::vector<std::string> out;
  for (const char* f : {"ground_truth.json", "odometry.json", "fingerprints.json", "scans.json",
                        "scans.ply", "campaign.json", "walls.csv"}) {
    if (FileExists(dir + "/" + f)) out.push_back(dir + "/" + f);
  }
  return out;
}

Campaign ReadParsedCampaign(const std::string& dir) {
  Campaign c;
  const std::string summary_path = dir + "/campaign.json";
  c.name = dir;
  if (FileExists(summary_path)) {
    c.name = GetString(ReadJsonFile(summary_path), "name", summary_path, "campaign");
  }
  const std::string gt_path = dir + "/ground_truth.json";
  if (!FileExists(gt_path)) throw InputError(gt_path, 0, "missing: synthesis needs ground truth");
  c.ground_truth = ReadTrajectoryJson(gt_path);
  if (FileExists(dir + "/odometry.json")) c.odometry = ReadTrajectoryJson(dir + "/odometry.json");
  if (FileExists(dir + "/fingerprints.json")) {
    c.radio = ReadRadioScansJson(dir + "/fingerprints.json");
  }
  if (FileExists(dir + "/walls.csv")) c.walls = ReadWallsCsv(dir + "/walls.csv");
  const std::string scans_json = dir + "/scans.json", scans_ply = dir + "/scans.ply";
  if (!FileExists(scans_json)) return c;
  for (const ScanPoints& sp : ReadScans(scans_json, scans_ply)) {
    LaserScan scan;
    scan.t_s = sp.t_s;
    scan.angle_min_rad = sp.angle_min_rad;
    scan.angle_increment_rad = sp.angle_increment_rad;
    scan.range_min_m = sp.range_min_m;
    scan.range_max_m = sp.range_max_m;
    scan.robot_from_sensor = sp.robot_from_sensor;
    scan.ranges_m.assign(static_cast<size_t>(std::max(0, sp.num_beams)), 0.0f);
    for (size_t k = 0; k < sp.p_in_sensor.size() && k < sp.beam.size(); ++k) {
      if (sp.beam[k] >= scan.ranges_m.size()) {
        throw InputError(scans_json, 0, "beam: index beyond num_beams");
      }
      scan.ranges_m[sp.beam[k]] = sp.p_in_sensor[k].norm();
    }
    c.scans.push_back(std::move(scan));
  }
  if (!c.scans.empty()) c.robot_from_lidar = c.scans.front().robot_from_sensor;
  return c;
}

void WriteSynthesizedJson(const std::string& path, const SynthesizeOptions& options,
                          const SynthesisSummary& summary, const Provenance& provenance) {
  Json doc = NewDocument("radioslam.synthesized", 1, provenance);
  doc["synthesized"] = summary.synthesized;
  doc["kept"] = summary.kept;
  doc["seed"] = options.seed;
  doc["radio_world"] = summary.radio_world;
  doc["radio_walls"] = options.radio && options.walls;
  const OdometryParams& d = options.drift;
  if (options.odometry) {
    doc["drift"] = {{"wheel_base_m", d.wheel_base_m},
                    {"left_scale", d.left_scale},
                    {"right_scale", d.right_scale},
                    {"wheel_noise_m_per_sqrt_m", d.wheel_noise_m_per_sqrt_m},
                    {"heading_bias_rad_s", d.heading_bias_rad_s},
                    {"heading_bias_walk_rad_s_per_sqrt_s", d.heading_bias_walk_rad_s_per_sqrt_s},
                    {"heading_noise_rad_per_sqrt_s", d.heading_noise_rad_per_sqrt_s}};
  }
  doc["ground_truth_rate_hz"] = options.ground_truth_rate_hz;
  doc["num_ground_truth_real"] = summary.num_ground_truth_real;
  doc["num_ground_truth_interpolated"] = summary.num_ground_truth_interpolated;
  doc["num_odometry"] = summary.num_odometry;
  doc["num_wifi_scans"] = summary.num_wifi_scans;
  doc["num_lte_scans"] = summary.num_lte_scans;
  WriteJsonFile(path, doc, true);
}

}  // namespace rs
