#include "pipeline/sim/world.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/io/atomic_file.h"
#include "pipeline/io/strict_yaml.h"
#include "pipeline/sim/floor_plan.h"
#include "pipeline/sim/geometry.h"

namespace rs {
namespace {

std::map<std::string, Eigen::Vector2d> ReadPlaces(StrictMap m, const YAML::Node& node) {
  std::map<std::string, Eigen::Vector2d> places;
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string name = kv.first.Scalar();
      places[name] = m.Vec2(name);
    }
  }
  m.Finish();
  return places;
}

void ReadRoute(StrictMap m, const std::map<std::string, Eigen::Vector2d>& places,
               RouteParams* route) {
  route->speed_m_s = m.Positive("speed_m_s", route->speed_m_s);
  route->turn_radius_m = m.Positive("turn_radius_m", route->turn_radius_m);
  route->turn_rate_rad_s = m.Positive("turn_rate_rad_s", route->turn_rate_rad_s);
  route->max_arc_turn_rad = m.Positive("max_arc_turn_rad", route->max_arc_turn_rad);
  route->rate_hz = m.Positive("rate_hz", route->rate_hz);
  // Bounds keep the sample count of a route (and the memory of a simulation) reasonable.
  if (route->rate_hz > 1000.0) m.Fail("rate_hz", "must be <= 1000 (Hz)");
  route->clearance_m = m.NonNegative("clearance_m", route->clearance_m);
  const YAML::Node list = m.Child("waypoints");
  RequireSequence(list, m.origin(), m.Path("waypoints"));
  if (list.size() < 2) m.Fail("waypoints", "expected at least 2 waypoints");
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string key = m.Path("waypoints") + "[" + std::to_string(k) + "]";
    Eigen::Vector2d p;
    if (list[k].IsScalar()) {
      const auto it = places.find(list[k].Scalar());
      if (it == places.end()) {
        throw InputError(m.origin(), LineOf(list[k]),
                         key + ": unknown place '" + list[k].Scalar() + "'");
      }
      p = it->second;
    } else {
      p = ToVec2(list[k], m.origin(), key);
    }
    if (!route->waypoints.empty() && (p - route->waypoints.back()).norm() < 1e-6) {
      throw InputError(m.origin(), LineOf(list[k]), key + ": repeats the previous waypoint");
    }
    route->waypoints.push_back(p);
    route->waypoint_lines.push_back(LineOf(list[k]));
  }
  m.Finish();
}

void ReadOdometry(StrictMap m, OdometryParams* o) {
  o->wheel_base_m = m.Positive("wheel_base_m", o->wheel_base_m);
  o->left_scale = m.Positive("left_scale", o->left_scale);
  o->right_scale = m.Positive("right_scale", o->right_scale);
  o->wheel_noise_m_per_sqrt_m =
      m.NonNegative("wheel_noise_m_per_sqrt_m", o->wheel_noise_m_per_sqrt_m);
  o->heading_bias_rad_s = m.Number("heading_bias_rad_s", o->heading_bias_rad_s);
  o->heading_bias_walk_rad_s_per_sqrt_s =
      m.NonNegative("heading_bias_walk_rad_s_per_sqrt_s", o->heading_bias_walk_rad_s_per_sqrt_s);
  o->heading_noise_rad_per_sqrt_s =
      m.NonNegative("heading_noise_rad_per_sqrt_s", o->heading_noise_rad_per_sqrt_s);
  m.Finish();
}

void ReadDevices(StrictMap* m, bool lte, RadioParams* radio) {
  const YAML::Node list = m->Child("devices");
  RequireSequence(list, m->origin(), m->Path("devices"));
  std::set<std::string> names;
  for (size_t k = 0; k < list.size(); ++k) {
    StrictMap d(list[k], m->origin(), m->Path("devices") + "[" + std::to_string(k) + "]");
    RadioDevice dev;
    dev.name = d.String("name", "");
    if (dev.name.empty() || dev.name.find(',') != std::string::npos) {
      d.Fail("name", "expected a non-empty name without commas");
    }
    if (!names.insert(dev.name).second) d.Fail("name", "duplicate device name");
    dev.period_s = d.Positive("period_s", dev.period_s);
    if (dev.period_s < 0.01) d.Fail("period_s", "must be >= 0.01 (s)");
    dev.jitter_s = d.NonNegative("jitter_s", dev.jitter_s);
    if (dev.jitter_s >= dev.period_s / 2) d.Fail("jitter_s", "must be < period_s / 2");
    dev.offset_s = d.NonNegative("offset_s", dev.offset_s);
    dev.bias_db = d.Number("bias_db", 0.0);
    if (lte) {
      dev.earfcn = d.Int("earfcn", -1);
      if (dev.earfcn < 0) d.Fail("earfcn", "missing or negative");
    }
    d.Finish();
    radio->devices.push_back(dev);
  }
}

void ReadRadioCommon(StrictMap* m, RadioParams* r) {
  r->p0_dbm = m->Number("p0_dbm", r->p0_dbm);
  r->path_loss_exponent = m->Positive("path_loss_exponent", r->path_loss_exponent);
  r->shadowing_sigma_db = m->NonNegative("shadowing_sigma_db", r->shadowing_sigma_db);
  r->shadowing_decorrelation_m =
      m->Positive("shadowing_decorrelation_m", r->shadowing_decorrelation_m);
  r->noise_sigma_db = m->NonNegative("noise_sigma_db", r->noise_sigma_db);
  r->threshold_dbm = m->Number("threshold_dbm", r->threshold_dbm);
  r->miss_probability = m->Probability("miss_probability", r->miss_probability);
  r->miss_ramp_db = m->NonNegative("miss_ramp_db", r->miss_ramp_db);
  r->max_wall_loss_db = m->NonNegative("max_wall_loss_db", r->max_wall_loss_db);
  r->wall_attenuation_scale = m->NonNegative("wall_attenuation_scale", r->wall_attenuation_scale);
  r->penetration_loss_db = m->NonNegative("penetration_loss_db", r->penetration_loss_db);
}

void ReadWifi(StrictMap m, World* world) {
  RadioParams& r = world->wifi;
  ReadRadioCommon(&m, &r);
  ReadDevices(&m, false, &r);
  const YAML::Node list = m.Child("aps");
  RequireSequence(list, m.origin(), m.Path("aps"));
  std::set<int> ids;
  for (size_t k = 0; k < list.size(); ++k) {
    StrictMap a(list[k], m.origin(), m.Path("aps") + "[" + std::to_string(k) + "]");
    AccessPoint ap;
    ap.id = a.Int("id", -1);
    if (ap.id < 0 || ap.id > 65535) a.Fail("id", "missing or outside 0..65535");
    if (!ids.insert(ap.id).second) a.Fail("id", "duplicate access point id");
    ap.position_m = a.Vec2("position");
    ap.p0_dbm = a.Number("p0_dbm", r.p0_dbm);
    ap.path_loss_exponent = a.Positive("path_loss_exponent", r.path_loss_exponent);
    ap.shadowing_sigma_db = a.NonNegative("shadowing_sigma_db", r.shadowing_sigma_db);
    a.Finish();
    world->aps.push_back(ap);
  }
  m.Finish();
}

void ReadLte(StrictMap m, World* world) {
  RadioParams& r = world->lte;
  ReadRadioCommon(&m, &r);
  ReadDevices(&m, true, &r);
  const YAML::Node list = m.Child("cells");
  RequireSequence(list, m.origin(), m.Path("cells"));
  std::set<std::pair<int, int>> ids;
  for (size_t k = 0; k < list.size(); ++k) {
    StrictMap c(list[k], m.origin(), m.Path("cells") + "[" + std::to_string(k) + "]");
    LteCell cell;
    cell.pci = c.Int("pci", -1);
    if (cell.pci < 0 || cell.pci > 503) c.Fail("pci", "missing or outside 0..503");
    cell.position_m = c.Vec2("position");
    cell.p0_dbm = c.Number("p0_dbm", r.p0_dbm);
    cell.path_loss_exponent = c.Positive("path_loss_exponent", r.path_loss_exponent);
    cell.shadowing_sigma_db = c.NonNegative("shadowing_sigma_db", r.shadowing_sigma_db);
    const YAML::Node bands = c.Child("earfcns");
    RequireSequence(bands, m.origin(), c.Path("earfcns"));
    if (bands.size() == 0) c.Fail("earfcns", "expected at least one EARFCN");
    for (size_t b = 0; b < bands.size(); ++b) {
      cell.earfcn = ToInt(bands[b], m.origin(), c.Path("earfcns") + "[" + std::to_string(b) + "]");
      if (cell.earfcn < 0) c.Fail("earfcns", "EARFCNs must be >= 0");
      if (!ids.insert({cell.earfcn, cell.pci}).second) c.Fail("pci", "duplicate (earfcn, pci)");
      world->cells.push_back(cell);
    }
    c.Finish();
  }
  for (const RadioDevice& d : r.devices) {
    if (std::none_of(world->cells.begin(), world->cells.end(),
                     [&](const LteCell& c) { return c.earfcn == d.earfcn; })) {
      m.Fail("devices", "device '" + d.name + "' scans EARFCN " + std::to_string(d.earfcn) +
                            " but no cell transmits on it");
    }
  }
  m.Finish();
}

void ReadLidar(StrictMap m, LidarParams* l) {
  l->rate_hz = m.Positive("rate_hz", l->rate_hz);
  if (l->rate_hz > 100.0) m.Fail("rate_hz", "must be <= 100 (Hz)");
  l->fov_deg = m.Positive("fov_deg", l->fov_deg);
  if (l->fov_deg > 360.0) m.Fail("fov_deg", "must be <= 360");
  l->beams = m.Int("beams", l->beams);
  if (l->beams < 2 || l->beams > 65535) m.Fail("beams", "must be in 2..65535");
  l->range_min_m = m.NonNegative("range_min_m", l->range_min_m);
  l->range_max_m = m.Positive("range_max_m", l->range_max_m);
  if (l->range_max_m <= l->range_min_m) m.Fail("range_max_m", "must exceed range_min_m");
  l->range_noise_m = m.NonNegative("range_noise_m", l->range_noise_m);
  l->dropout_probability = m.Probability("dropout_probability", l->dropout_probability);
  if (m.Has("robot_from_sensor")) {
    const auto v =
        ToNumbers(m.Child("robot_from_sensor"), m.origin(), m.Path("robot_from_sensor"), 3);
    l->robot_from_sensor = Se2(v[0], v[1], v[2]);
  } else {
    m.Child("robot_from_sensor");
  }
  m.Finish();
}

// Every straight route leg must keep clearance_m from every wall.
void CheckRoute(const World& world, const std::string& origin) {
  const RouteParams& r = world.route;
  for (size_t k = 0; k + 1 < r.waypoints.size(); ++k) {
    const Segment leg{r.waypoints[k], r.waypoints[k + 1]};
    for (const Wall& w : world.walls) {
      const double d = sim::SegmentDistance(leg, w.segment);
      if (d < r.clearance_m) {
        char buf[200];
        std::snprintf(buf, sizeof(buf),
                      "route.waypoints[%zu]: leg to the next waypoint passes %.2f m from wall "
                      "(%.2f, %.2f)-(%.2f, %.2f) (clearance_m %.2f)",
                      k, d, w.segment.a.x(), w.segment.a.y(), w.segment.b.x(), w.segment.b.y(),
                      r.clearance_m);
        throw InputError(origin, r.waypoint_lines[k], buf);
      }
    }
  }
}

}  // namespace

std::string WifiBssid(int id) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "02:00:00:00:%02x:%02x", (id >> 8) & 0xff, id & 0xff);
  return buf;
}

World LoadWorldFromString(const std::string& yaml_text, const std::string& origin) {
  const YAML::Node root = LoadStrictYaml(yaml_text, origin);
  if (!root.IsMap()) throw InputError(origin, LineOf(root), "expected a world mapping");
  World world;
  world.source = origin;
  StrictMap m(root, origin, "");
  world.name = m.String("name", "");
  if (world.name.empty()) m.Fail("name", "missing");
  sim::ReadFloorPlan(m.Map("walls"), &world.walls);
  const YAML::Node places_node = m.Child("places");
  const auto places = ReadPlaces(StrictMap(places_node, origin, "places"), places_node);
  ReadRoute(m.Map("route"), places, &world.route);
  ReadOdometry(m.Map("odometry"), &world.odometry);
  ReadWifi(m.Map("wifi"), &world);
  world.lte.p0_dbm = -10.0;
  world.lte.path_loss_exponent = 3.0;
  world.lte.shadowing_sigma_db = 6.0;
  world.lte.shadowing_decorrelation_m = 10.0;
  world.lte.noise_sigma_db = 2.5;
  world.lte.threshold_dbm = -125.0;
  world.lte.wall_attenuation_scale = 0.5;
  world.lte.penetration_loss_db = 12.0;
  world.lte.max_wall_loss_db = 20.0;
  if (m.Has("lte")) {
    ReadLte(m.Map("lte"), &world);
  } else {
    m.Child("lte");
  }
  ReadLidar(m.Map("lidar"), &world.lidar);
  m.Finish();
  CheckRoute(world, origin);
  return world;
}

World LoadWorld(const std::string& path) {
  return LoadWorldFromString(ReadFileToString(path), path);
}

}  // namespace rs
