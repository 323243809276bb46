#include "pipeline/eval/overlay.h"

#include <algorithm>
#include <array>

#include "pipeline/core/trajectory.h"
#include "pipeline/viz/plot.h"

namespace rs {
namespace {

void AddWalls(const std::vector<Segment>& walls, viz::Figure* figure) {
  if (walls.empty()) return;
  std::vector<std::array<double, 4>> segments;
  for (const Segment& w : walls) segments.push_back({w.a.x(), w.a.y(), w.b.x(), w.b.y()});
  figure->AddSegments(segments, {170, 170, 170}, 1.0, "walls");
}

viz::Series Line(const std::string& label, viz::Color color, const Trajectory& t, double width) {
  viz::Series s;
  s.label = label;
  s.color = color;
  s.width_px = width;
  for (const StampedPose& p : t) {
    s.x.push_back(p.world_from_robot.x());
    s.y.push_back(p.world_from_robot.y());
  }
  return s;
}

}  // namespace

void SaveOverlayPng(const std::string& path, const Trajectory& ground_truth,
                    const std::vector<OverlayTrack>& tracks, const std::vector<Segment>& walls,
                    const std::string& title, int width_px, int height_px) {
  viz::Figure figure(width_px, height_px, title, "x (m)", "y (m)");
  figure.SetEqualAspect(true);
  AddWalls(walls, &figure);
  for (const OverlayTrack& t : tracks) {
    viz::Color color = viz::Palette(4);
    std::string label = t.name;
    if (t.name == "odometry") color = viz::Palette(3);
    if (t.name == "wifi") color = viz::Palette(0), label = "WiFi SLAM";
    if (t.name == "lte") color = viz::Palette(1), label = "LTE SLAM";
    if (t.name == "fused") color = viz::Palette(5), label = "WiFi+LTE SLAM";
    if (t.name == "lidar") color = viz::Palette(2), label = "Radio+LiDAR SLAM";
    if (t.name == "odometry") label = "odometry";
    figure.Add(Line(label, color, t.trajectory, 2.5));
  }
  // The truth last and thin, on top of the estimates, so a good estimate does not hide it.
  figure.Add(Line("ground truth", {0, 0, 0}, ground_truth, 1.0));
  figure.SavePng(path);
}

void SaveSessionOverlayPng(const std::string& path, const Trajectory& ground_truth,
                           const Trajectory& estimate, const std::vector<double>& session_starts_s,
                           const std::vector<std::string>& names, const std::vector<Segment>& walls,
                           const std::string& title, int width_px, int height_px) {
  viz::Figure figure(width_px, height_px, title, "x (m)", "y (m)");
  figure.SetEqualAspect(true);
  AddWalls(walls, &figure);
  std::vector<Trajectory> parts(session_starts_s.size() + 1);
  for (const StampedPose& p : estimate) {
    parts[SessionOf(session_starts_s, p.t_s)].push_back(p);
  }
  for (size_t k = 0; k < parts.size(); ++k) {
    if (parts[k].empty()) continue;
    std::string label;
    if (k < 10) label = k < names.size() ? names[k] : "session " + std::to_string(k);
    if (k == 10) label = "...";
    figure.Add(Line(label, viz::Palette(static_cast<int>(k)), parts[k], 2.0));
  }
  figure.Add(Line("ground truth", {0, 0, 0}, ground_truth, 1.0));
  figure.SavePng(path);
}

}  // namespace rs
