// Readers and writers of the intermediate formats (docs/formats.md). Every reader
// validates its input and throws InputError naming the file and the field or line.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/trajectory.h"
#include "pipeline/core/types.h"
#include "pipeline/io/provenance.h"

namespace rs {

// radioslam.trajectory v1 (JSON) ------------------------------------------------------
// `segment_starts_s` (optional): times of poses that start a new segment (a session), i.e.
// the motion from the previous pose was not measured (e.g. the next smartphone trace).
// `session_names` (optional, empty or one per session, the first included): their names.
void WriteTrajectoryJson(const std::string& path, const Trajectory& trajectory,
                         const Provenance& provenance,
                         const std::vector<double>& segment_starts_s = {},
                         const std::vector<std::string>& session_names = {});
// With `segment_starts_s`, also reads them (empty when the file has none); each must be the
// time of a pose after the first, increasing. With `session_names`, also reads those (empty
// when the file has none): distinct non-empty strings, one per session. Either pointer reads
// and checks both keys; without them neither is looked at.
Trajectory ReadTrajectoryJson(const std::string& path,
                              std::vector<double>* segment_starts_s = nullptr,
                              std::vector<std::string>* session_names = nullptr);

// radioslam.trajectory_binary v1 (`odometry.bin`) ------------------------------------
// The same content as the JSON form, for stages that read the 10 Hz odometry: the line
// "radioslam.binary", one line of compact JSON (schema, provenance, frame, columns, record,
// num_poses and the optional segment_starts_s / session_names) and num_poses records of four
// little-endian float64 (t_s, x_m, y_m, theta_rad). Doubles are stored exactly, so reading it
// gives the same poses as reading the JSON. Checked like the JSON: a wrong magic, schema,
// record type, body size (truncation), non-finite value or non-increasing time is an
// InputError naming the file and the pose.
void WriteTrajectoryBinary(const std::string& path, const Trajectory& trajectory,
                           const Provenance& provenance,
                           const std::vector<double>& segment_starts_s = {},
                           const std::vector<std::string>& session_names = {});
Trajectory ReadTrajectoryBinary(const std::string& path,
                                std::vector<double>* segment_starts_s = nullptr,
                                std::vector<std::string>* session_names = nullptr);
// True when `path` starts with the binary magic line.
bool IsBinaryFile(const std::string& path);
// Either form, by content: ReadTrajectoryBinary for a binary file, else ReadTrajectoryJson.
Trajectory ReadTrajectory(const std::string& path, std::vector<double>* segment_starts_s = nullptr,
                          std::vector<std::string>* session_names = nullptr);

// SessionOf (the session of a time): pipeline/core/trajectory.h.

// The segment starts of `trajectory` (sessions given by `segment_starts_s` of another
// trajectory on the same clock, e.g. the odometry): the first pose time of each session after
// the first that has a pose. `names` (one per session or empty) is thinned alike into
// `kept_names`: a session with no pose in `trajectory` is dropped.
std::vector<double> SessionStartsOn(const Trajectory& trajectory,
                                    const std::vector<double>& segment_starts_s,
                                    const std::vector<std::string>& names,
                                    std::vector<std::string>* kept_names);

// TUM text: "t x y z qx qy qz qw" per line, z = 0, yaw-only quaternion.
void WriteTrajectoryTum(const std::string& path, const Trajectory& trajectory);
Trajectory ReadTrajectoryTum(const std::string& path);

// radioslam.fingerprints v1 (JSON): raw radio scans, one entry per device scan.
void WriteRadioScansJson(const std::string& path, const std::vector<RadioScan>& scans,
                         const Provenance& provenance);
std::vector<RadioScan> ReadRadioScansJson(const std::string& path);

// radioslam.constraints v1 (JSON).
// `extra_json` is a JSON object text merged at top level (e.g. statistics); may be empty.
void WriteConstraintsJson(const std::string& path, const std::vector<Constraint>& constraints,
                          const Provenance& provenance, const std::string& extra_json = "");
std::vector<Constraint> ReadConstraintsJson(const std::string& path);

// radioslam.scans v1: per-scan metadata in JSON plus points in a binary PLY.
void WriteScans(const std::string& json_path, const std::string& ply_path,
                const std::vector<ScanPoints>& scans, const Provenance& provenance);
std::vector<ScanPoints> ReadScans(const std::string& json_path, const std::string& ply_path);

// Plain binary PLY point cloud (x, y, z float) for viewers.
void WritePointCloudPly(const std::string& path, const std::vector<Eigen::Vector2f>& points);

}  // namespace rs
