#include "pipeline/core/error.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"

namespace rs {

constexpr char kConstraintSchema[] = "radioslam.constraints";

void WriteConstraintsJson(const std::string& path, const std::vector<Constraint>& constraints,
                          const Provenance& provenance, const std::string& extra_json) {
  Json doc = NewDocument(kConstraintSchema, 1, provenance);
  if (!extra_json.empty()) {
    const Json extra = Json::parse(extra_json);
    for (const auto& kv : extra.items()) doc[kv.key()] = kv.value();
  }
  Json list = Json::array();
  for (const Constraint& c : constraints) {
    Json j;
    j["source"] = c.source;
    j["t_i_s"] = c.t_i_s;
    j["t_j_s"] = c.t_j_s;
    if (c.type == Constraint::Type::kSe2) {
      j["type"] = "se2";
      j["i_from_j"] = {c.i_from_j.x(), c.i_from_j.y(), c.i_from_j.theta()};
      Json info = Json::array();
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) info.push_back(c.information(r, k));
      j["information"] = std::move(info);
    } else {
      j["type"] = "distance";
      j["distance_m"] = c.distance_m;
      j["sigma_m"] = c.sigma_m;
      // Optional, absent = gaussian (files written before the field read the same).
      if (c.form != DistanceForm::kGaussian) j["form"] = DistanceFormName(c.form);
    }
    Json attributes = Json::object();
    for (const auto& kv : c.attributes) attributes[kv.first] = kv.second;
    j["attributes"] = std::move(attributes);
    list.push_back(std::move(j));
  }
  doc["constraints"] = std::move(list);
  WriteJsonFile(path, doc);
}

std::vector<Constraint> ReadConstraintsJson(const std::string& path) {
  const Json doc = ReadJsonFile(path);
  CheckSchema(doc, path, kConstraintSchema, 1);
  const Json& list = GetArray(doc, "constraints", path, "");
  std::vector<Constraint> out;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "constraints[" + std::to_string(i) + "]";
    const Json& j = list[i];
    Constraint c;
    c.source = GetString(j, "source", path, where);
    c.t_i_s = GetNumber(j, "t_i_s", path, where);
    c.t_j_s = GetNumber(j, "t_j_s", path, where);
    const std::string type = GetString(j, "type", path, where);
    if (type == "se2") {
      c.type = Constraint::Type::kSe2;
      const Json& t = GetArray(j, "i_from_j", path, where);
      const Json& info = GetArray(j, "information", path, where);
      if (t.size() != 3) throw InputError(path, 0, where + ".i_from_j: expected [x, y, theta]");
      if (info.size() != 9) throw InputError(path, 0, where + ".information: expected 9 numbers");
      c.i_from_j = Se2(AsNumber(t[0], path, where + ".i_from_j[0]"),
                       AsNumber(t[1], path, where + ".i_from_j[1]"),
                       AsNumber(t[2], path, where + ".i_from_j[2]"));
      for (int k = 0; k < 9; ++k) {
        c.information(k / 3, k % 3) =
            AsNumber(info[k], path, where + ".information[" + std::to_string(k) + "]");
      }
    } else if (type == "distance") {
      c.type = Constraint::Type::kDistance;
      c.distance_m = GetNumber(j, "distance_m", path, where);
      c.sigma_m = GetNumber(j, "sigma_m", path, where);
      if (!(c.sigma_m > 0.0)) throw InputError(path, 0, where + ".sigma_m: must be > 0");
      if (c.distance_m < 0.0) throw InputError(path, 0, where + ".distance_m: must be >= 0");
      if (j.contains("form")) {
        const std::string form = GetString(j, "form", path, where);
        if (!ParseDistanceForm(form, &c.form)) {
          throw InputError(path, 0, where + ".form: '" + form + "' is not gaussian or within");
        }
      }
    } else {
      throw InputError(path, 0, where + ".type: '" + type + "' is not se2 or distance");
    }
    if (j.contains("attributes") && j.at("attributes").is_object()) {
      for (const auto& kv : j.at("attributes").items()) {
        c.attributes.emplace_back(kv.key(),
                                  AsNumber(kv.value(), path, where + ".attributes." + kv.key()));
      }
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace rs
