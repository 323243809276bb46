// The radio map (paper Sec. IV output): fingerprints placed at their optimized poses, plus
// interpolated RSS heatmaps of the most seen transmitters and a coverage plot.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"
#include "pipeline/io/map_server.h"
#include "pipeline/io/provenance.h"
#include "pipeline/radio/fingerprint.h"

namespace rs::radio {

// Options of rs-radio-map (config section "radio_map").
struct RadioMapOptions {
  // Fingerprints are merged as the model recorded (rs-radio-map --model, train.fingerprint),
  // so the map's entries are the pose-graph nodes.
  // Number of transmitter heatmaps written (the most seen; ties: stronger mean RSS, then name).
  int num_heatmaps = 4;
  // Heatmap grid cell size (m).
  double cell_m = 0.5;
  // Gaussian kernel standard deviation of the RSS interpolation (m).
  double kernel_sigma_m = 2.0;
  // Cells farther than this from every observation of the transmitter are left empty (m).
  double max_range_m = 5.0;
  // Margin added around the fingerprint locations (m).
  double margin_m = 3.0;
  // Coverage plot cell size (m).
  double coverage_cell_m = 2.0;
  // A fingerprint in the gap between two sessions of the trajectory, at most this long (s)
  // after the earlier session's last pose or before the later one's first, is placed at that
  // pose; farther into the gap it is left out (never interpolated across the gap), as
  // radio_loops.session_end_snap_s places the graph's nodes (LocateInSessions). Set both alike
  // (tests/stages/configs_test.cc checks every file in configs/). Why two keys: each stage reads
  // its own section only, and no file read by both carries it (the model records training,
  // which snaps nothing: it learns from measured motion only).
  double session_end_snap_s = 2.0;

  void Visit(FieldVisitor& v);
  void Check() const;
};

struct RadioMapEntry {
  double t_s = 0.0;
  Se2 world_from_robot;
  std::vector<int> ids;  // Into RadioMap::transmitters.names.
  std::vector<double> rss_dbm;
};

struct RadioMap {
  Technology technology = Technology::kWifi;
  TransmitterTable transmitters;
  std::vector<RadioMapEntry> entries;  // Time sorted.
  // Fingerprints whose time the trajectory does not cover (outside it, or in a session gap
  // farther than session_end_snap_s from both its ends).
  int num_outside_trajectory = 0;
};

// Places each fingerprint of `set` at the trajectory pose at its time (PoseInSessions of the
// trajectory's sessions `segment_starts_s`: interpolated within a session, snapped to a
// session's end within session_end_snap_s, else left out); entries keep the scan's time.
RadioMap BuildRadioMap(const FingerprintSet& set, const Trajectory& trajectory,
                       const std::vector<double>& segment_starts_s = {},
                       double session_end_snap_s = 0.0);

// radioslam.radio_map v1 (JSON) and CSV (t_s,x_m,y_m,technology,transmitter,rss_dbm).
void WriteRadioMapJson(const std::string& path, const RadioMap& map, const Provenance& provenance);
void WriteRadioMapCsv(const std::string& path, const RadioMap& map);

// Transmitters ranked for heatmaps (most observations first); at most `count`.
std::vector<int> RankTransmitters(const RadioMap& map, int count);

// Its plots (heatmaps, coverage): SaveRadioMapPlots in pipeline/radio/radio_plots.h.

}  // namespace rs::radio
