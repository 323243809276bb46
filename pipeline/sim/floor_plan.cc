#include "pipeline/sim/floor_plan.h"

#include <cstdio>

#include "pipeline/core/error.h"
#include "pipeline/sim/geometry.h"

namespace rs {
namespace sim {
namespace {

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
  RequireSequence(node, origin, key);
  if (node.size() < min_points) {
    throw InputError(origin, LineOf(node),
                     key + ": expected at least " + std::to_string(min_points) + " points");
  }
  std::vector<Eigen::Vector2d> points;
  for (size_t k = 0; k < node.size(); ++k) {
    points.push_back(ToVec2(node[k], origin, key + "[" + std::to_string(k) + "]"));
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
    const auto v = ToNumbers(m.Child("segment"), origin, m.Path("segment"), 4);
    walls->push_back({{Eigen::Vector2d(v[0], v[1]), Eigen::Vector2d(v[2], v[3])}, db});
  }
  if (m.Has("rect")) {
    ++shapes;
    const auto v = ToNumbers(m.Child("rect"), origin, m.Path("rect"), 4);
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
    const auto v = ToNumbers(m.Child("pillar"), origin, m.Path("pillar"), 3);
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
    const auto v = ToNumbers(r.Child("rect"), origin, r.Path("rect"), 4);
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
      const int line = LineOf(node);
      if (side == "south") doors->push_back({{c, v[1]}, width, line});
      if (side == "north") doors->push_back({{c, v[3]}, width, line});
      if (side == "west") doors->push_back({{v[0], c}, width, line});
      if (side == "east") doors->push_back({{v[2], c}, width, line});
    }
  }
  if (shapes != 1) {
    throw InputError(origin, LineOf(node),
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
    if (len <= 0.0 || PointSegmentDistance(door.p_in_world, w.segment) > 0.15) {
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

}  // namespace

void ReadFloorPlan(StrictMap m, std::vector<Wall>* walls_out) {
  const std::string& origin = m.origin();
  const double db = m.NonNegative("attenuation_db", 5.0);
  const double door_m = m.Positive("door_width_m", 1.0);
  std::vector<Door> doors;
  const YAML::Node items = m.Child("items");
  RequireSequence(items, origin, m.Path("items"));
  for (size_t k = 0; k < items.size(); ++k) {
    ReadWallItem(items[k], origin, m.Path("items") + "[" + std::to_string(k) + "]", db, door_m,
                 walls_out, &doors);
  }
  if (m.Has("doors")) {
    const YAML::Node list = m.Child("doors");
    RequireSequence(list, origin, m.Path("doors"));
    for (size_t k = 0; k < list.size(); ++k) {
      const std::string key = m.Path("doors") + "[" + std::to_string(k) + "]";
      RequireSequence(list[k], origin, key);
      const auto v = ToNumbers(list[k], origin, key, list[k].size() == 3 ? 3 : 2);
      doors.push_back({{v[0], v[1]}, v.size() == 3 ? v[2] : door_m, LineOf(list[k])});
    }
  } else {
    m.Child("doors");
  }
  m.Finish();
  for (const Door& d : doors) CutDoor(d, origin, walls_out);
  if (walls_out->empty()) m.Fail("items", "the floor plan has no walls");
}

}  // namespace sim
}  // namespace rs
