#include "pipeline/core/types.h"

#include <cmath>

#include "pipeline/core/error.h"

namespace rs {

const char* TechnologyName(Technology tech) { return tech == Technology::kWifi ? "wifi" : "lte"; }

bool ParseTechnology(const std::string& name, Technology* tech) {
  if (name == "wifi") {
    *tech = Technology::kWifi;
    return true;
  }
  if (name == "lte") {
    *tech = Technology::kLte;
    return true;
  }
  return false;
}

Technology TechnologyOrThrow(const std::string& name, const std::string& file, int line,
                             const std::string& field) {
  Technology tech;
  if (!ParseTechnology(name, &tech)) {
    throw InputError(file, line,
                     (field.empty() ? "" : field + ": ") + "'" + name + "' is not wifi or lte");
  }
  return tech;
}

const char* DistanceFormName(DistanceForm form) {
  return form == DistanceForm::kGaussian ? "gaussian" : "within";
}

bool ParseDistanceForm(const std::string& name, DistanceForm* form) {
  if (name == "gaussian") {
    *form = DistanceForm::kGaussian;
    return true;
  }
  if (name == "within") {
    *form = DistanceForm::kWithin;
    return true;
  }
  return false;
}

ScanPoints ToPoints(const LaserScan& scan) {
  ScanPoints out;
  out.t_s = scan.t_s;
  out.angle_min_rad = scan.angle_min_rad;
  out.angle_increment_rad = scan.angle_increment_rad;
  out.range_min_m = scan.range_min_m;
  out.range_max_m = scan.range_max_m;
  out.num_beams = static_cast<int>(scan.ranges_m.size());
  out.robot_from_sensor = scan.robot_from_sensor;
  for (size_t k = 0; k < scan.ranges_m.size(); ++k) {
    const float r = scan.ranges_m[k];
    if (!std::isfinite(r) || r < scan.range_min_m || r > scan.range_max_m) continue;
    const double a = scan.angle_min_rad + static_cast<double>(k) * scan.angle_increment_rad;
    out.p_in_sensor.emplace_back(static_cast<float>(r * std::cos(a)),
                                 static_cast<float>(r * std::sin(a)));
    out.beam.push_back(static_cast<uint16_t>(k));
  }
  return out;
}

const double* FindAttribute(const Constraint& c, const std::string& key) {
  for (const auto& [k, value] : c.attributes) {
    if (k == key) return &value;
  }
  return nullptr;
}

bool RejectedBySolve(const Constraint& c) {
  const double* w = FindAttribute(c, "robust_weight");
  return w != nullptr && !(*w >= 0.5);
}

}  // namespace rs
