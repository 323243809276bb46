#include "pipeline/sim/world.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/sim/geometry.h"
#include "pipeline/sim/strict_yaml.h"

namespace rs {
namespace {

using sim::StrictMap;

struct Door {
  Eigen::Vector2d p_in_world;
  double width_m;
  int line;
};

void AddPolyline(const std::vector<Eigen::Vector2d>& points, bool closed, double attenuation_db,
                 std::vector<Wall>* walls) {
  for (size_t k = 0; k + 1 < points.size(); ++k) {
    walls->push_back({{points[k], points[k + 1]}, attenuation_db});
  }
  if (closed && points.size() > 2)
    walls->push_back({{points.back(), points.front()}, attenuation_db});
}

void AddRect(double x0, double y0, double x1, double y1, double attenuation_db,
             std::vector<Wall>* walls) {
  AddPolyline({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, true, attenuation_db, walls);
}

std::vector<Eigen::Vector2d> ReadPoints(const YAML::Node& node, const std::string& origin,
                                        const std::string& key, size_t min_points) {
  sim::RequireSequence(node, origin, key);
  if (node.size() < min_points) {
    throw InputError(origin, sim::LineOf(node),
                     key + ": expected at least " + std::to_string(min_points) + " points");
  }
  std::vector<Eigen::Vector2d> points;
  for (size_t k = 0; k < node.size(); ++k) {
    points.push_back(sim::ToVec2(node[k], origin, key + "[" + std::to_string(k) + "]"));
  }
  return points;
}

// One entry of walls.items: exactly one shape key plus an optional attenuation_db.
void ReadWallItem(const YAML::Node& node, const std::string& origin, const std::string& key,
                  double default_db, double default_door_m, std::vector<Wall>* walls,
                  std::vector<Door>* doors) {
  StrictMap m(node, origin, key);
  const double db = m.NonNegative("attenuation_db", default_db);
  int shapes = 0;
  if (m.Has("segment")) {
    ++shapes;
    const auto v = sim::ToNumbers(m.Child("segment"), origin, m.Path("segment"), 4);
    walls->push_back({{Eigen::Vector2d(v[0], v[1]), Eigen::Vector2d(v[2], v[3])}, db});
  }
  if (m.Has("rect")) {
    ++shapes;
    const auto v = sim::ToNumbers(m.Child("rect"), origin, m.Path("rect"), 4);
    if (!(v[2] > v[0] && v[3] > v[1]))
      m.Fail("rect", "expected [x0, y0, x1, y1] with x1 > x0, y1 > y0");
    AddRect(v[0], v[1], v[2], v[3], db, walls);
  }
  if (m.Has("polyline")) {
    ++shapes;
    AddPolyline(ReadPoints(m.Child("polyline"), origin, m.Path("polyline"), 2), false, db, walls);
  }
  if (m.Has("polygon")) {
    ++shapes;
    AddPolyline(ReadPoints(m.Child("polygon"), origin, m.Path("polygon"), 3), true, db, walls);
  }
  if (m.Has("pillar")) {  // [cx, cy, size]: a square column.
    ++shapes;
    const auto v = sim::ToNumbers(m.Child("pillar"), origin, m.Path("pillar"), 3);
    if (!(v[2] > 0.0)) m.Fail("pillar", "size must be > 0");
    AddRect(v[0] - v[2] / 2, v[1] - v[2] / 2, v[0] + v[2] / 2, v[1] + v[2] / 2, db, walls);
  }
  if (m.Has("pillars")) {  // A row of square columns.
    ++shapes;
    StrictMap p = m.Map("pillars");
    const Eigen::Vector2d start = p.Vec2("start"), step = p.Vec2("step");
    const int count = p.Int("count", 1);
    const double size = p.Positive("size_m", 0.4);
    if (count < 1 || count > 1000) p.Fail("count", "must be in 1..1000");
    p.Finish();
    for (int k = 0; k < count; ++k) {
      const Eigen::Vector2d c = start + k * step;
      AddRect(c.x() - size / 2, c.y() - size / 2, c.x() + size / 2, c.y() + size / 2, db, walls);
    }
  }
  if (m.Has("rooms")) {  // A rectangle split evenly into `count` rooms along `axis`.
    ++shapes;
    StrictMap r = m.Map("rooms");
    const auto v = sim::ToNumbers(r.Child("rect"), origin, r.Path("rect"), 4);
    if (!(v[2] > v[0] && v[3] > v[1])) r.Fail("rect", "expected x1 > x0 and y1 > y0");
    const std::string axis = r.String("axis", "x");
    if (axis != "x" && axis != "y") r.Fail("axis", "expected 'x' or 'y'");
    const int count = r.Int("count", 1);
    if (count < 1 || count > 100) r.Fail("count", "must be in 1..100");
    const std::string side = r.String("doors", "none");
    const double offset = r.Number("door_offset_m", 0.0);
    const double width = r.Positive("door_width_m", default_door_m);
    if (side != "none" && side != "south" && side != "north" && side != "west" && side != "east") {
      r.Fail("doors", "expected none, south, north, west or east");
    }
    if ((axis == "x") != (side == "south" || side == "north" || side == "none")) {
      r.Fail("doors", "rooms split along x have doors south/north, along y west/east");
    }
    r.Finish();
    AddRect(v[0], v[1], v[2], v[3], db, walls);
    const bool along_x = axis == "x";
    const double lo = along_x ? v[0] : v[1], hi = along_x ? v[2] : v[3];
    const double room = (hi - lo) / count;
    for (int k = 0; k < count; ++k) {
      const double c = lo + (k + 0.5) * room + offset;
      if (k > 0) {
        const double s = lo + k * room;
        walls->push_back(along_x ? Wall{{{s, v[1]}, {s, v[3]}}, db}
                                 : Wall{{{v[0], s}, {v[2], s}}, db});
      }
      const int line = sim::LineOf(node);
      if (side == "south") doors->push_back({{c, v[1]}, width, line});
      if (side == "north") doors->push_back({{c, v[3]}, width, line});
      if (side == "west") doors->push_back({{v[0], c}, width, line});
      if (side == "east") doors->push_back({{v[2], c}, width, line});
    }
  }
  if (shapes != 1) {
    throw InputError(origin, sim::LineOf(node),
                     key +
                         ": expected exactly one of segment, rect, polyline, polygon, pillar, "
                         "pillars, rooms");
  }
  m.Finish();
}

// Cuts a gap of the door's width into every wall passing within 0.15 m of the door point.
void CutDoor(const Door& door, const std::string& origin, std::vector<Wall>* walls) {
  std::vector<Wall> out;
  bool cut = false;
  for (const Wall& w : *walls) {
    const Eigen::Vector2d ab = w.segment.b - w.segment.a;
    const double len = ab.norm();
    if (len <= 0.0 || sim::PointSegmentDistance(door.p_in_world, w.segment) > 0.15) {
      out.push_back(w);
      continue;
    }
    cut = true;
    const double u = (door.p_in_world - w.segment.a).dot(ab) / len;
    const double u0 = u - door.width_m / 2, u1 = u + door.width_m / 2;
    const Eigen::Vector2d dir = ab / len;
    if (u0 > 1e-3) out.push_back({{w.segment.a, w.segment.a + u0 * dir}, w.attenuation_db});
    if (len - u1 > 1e-3) out.push_back({{w.segment.a + u1 * dir, w.segment.b}, w.attenuation_db});
  }
  if (!cut) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "door at (%.2f, %.2f) is not on any wall", door.p_in_world.x(),
                  door.p_in_world.y());
    throw InputError(origin, door.line, std::string("walls.doors: ") + buf);
  }
  *walls = std::move(out);
}

void ReadWalls(StrictMap m, World* world) {
  const std::string& origin = m.origin();
  const double db = m.NonNegative("attenuation_db", 5.0);
  const double door_m = m.Positive("door_width_m", 1.0);
  std::vector<Door> doors;
  const YAML::Node items = m.Child("items");
  sim::RequireSequence(items, origin, m.Path("items"));
  for (size_t k = 0; k < items.size(); ++k) {
    ReadWallItem(items[k], origin, m.Path("items") + "[" + std::to_string(k) + "]", db, door_m,
                 &world->walls, &doors);
  }
  if (m.Has("doors")) {
    const YAML::Node list = m.Child("doors");
    sim::RequireSequence(list, origin, m.Path("doors"));
    for (size_t k = 0; k < list.size(); ++k) {
      const std::string key = m.Path("doors") + "[" + std::to_string(k) + "]";
      sim::RequireSequence(list[k], origin, key);
      const auto v = sim::ToNumbers(list[k], origin, key, list[k].size() == 3 ? 3 : 2);
      doors.push_back({{v[0], v[1]}, v.size() == 3 ? v[2] : door_m, sim::LineOf(list[k])});
    }
  } else {
    m.Child("doors");
  }
  m.Finish();
  for (const Door& d : doors) CutDoor(d, origin, &world->walls);
  if (world->walls.empty()) m.Fail("items", "the floor plan has no walls");
}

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
  route->clearance_m = m.NonNegative("clearance_m", route->clearance_m);
  const YAML::Node list = m.Child("waypoints");
  sim::RequireSequence(list, m.origin(), m.Path("waypoints"));
  if (list.size() < 2) m.Fail("waypoints", "expected at least 2 waypoints");
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string key = m.Path("waypoints") + "[" + std::to_string(k) + "]";
    Eigen::Vector2d p;
    if (list[k].IsScalar()) {
      const auto it = places.find(list[k].Scalar());
      if (it == places.end()) {
        throw InputError(m.origin(), sim::LineOf(list[k]),
                         key + ": unknown place '" + list[k].Scalar() + "'");
      }
      p = it->second;
    } else {
      p = sim::ToVec2(list[k], m.origin(), key);
    }
    if (!route->waypoints.empty() && (p - route->waypoints.back()).norm() < 1e-6) {
      throw InputError(m.origin(), sim::LineOf(list[k]), key + ": repeats the previous waypoint");
    }
    route->waypoints.push_back(p);
    route->waypoint_lines.push_back(sim::LineOf(list[k]));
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
  sim::RequireSequence(list, m->origin(), m->Path("devices"));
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
  sim::RequireSequence(list, m.origin(), m.Path("aps"));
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
  sim::RequireSequence(list, m.origin(), m.Path("cells"));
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
    sim::RequireSequence(bands, m.origin(), c.Path("earfcns"));
    if (bands.size() == 0) c.Fail("earfcns", "expected at least one EARFCN");
    for (size_t b = 0; b < bands.size(); ++b) {
      cell.earfcn =
          sim::ToInt(bands[b], m.origin(), c.Path("earfcns") + "[" + std::to_string(b) + "]");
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
        sim::ToNumbers(m.Child("robot_from_sensor"), m.origin(), m.Path("robot_from_sensor"), 3);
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
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(origin, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(origin, sim::LineOf(root), "expected a world mapping");
  World world;
  world.source = origin;
  StrictMap m(root, origin, "");
  world.name = m.String("name", "");
  if (world.name.empty()) m.Fail("name", "missing");
  ReadWalls(m.Map("walls"), &world);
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
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open world file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return LoadWorldFromString(buffer.str(), path);
}

}  // namespace rs
