#include "pipeline/graph/g2o.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>

#include "pipeline/core/error.h"
#include "pipeline/io/atomic_file.h"

namespace rs {
namespace {

struct RawEdge {
  long long i, j;
  GraphEdge edge;
};

std::vector<double> Numbers(const std::vector<std::string>& f, size_t first, size_t count,
                            const std::string& path, int line) {
  if (f.size() != first + count) {
    throw InputError(path, line,
                     f[0] + ": expected " + std::to_string(first + count - 1) + " fields, got " +
                         std::to_string(f.size() - 1));
  }
  std::vector<double> v(count);
  for (size_t k = 0; k < count; ++k) {
    if (!ParseDouble(f[first + k], &v[k])) {
      throw InputError(path, line,
                       f[0] + ": field " + std::to_string(first + k) + " '" + f[first + k] +
                           "' is not a number");
    }
  }
  return v;
}

long long Id(const std::string& token, const std::string& path, int line) {
  long long id = 0;
  if (!ParseInt(token, &id) || id < 0) {
    throw InputError(path, line, "vertex id '" + token + "' is not a non-negative integer");
  }
  return id;
}

// The records of a g2o file, by vertex id.
struct G2oRecords {
  std::map<long long, Se2> vertices;  // VERTEX_SE2 estimates.
  std::set<long long> ids, fixed;     // Every id of a vertex or an edge; FIX ids.
  std::vector<RawEdge> raw;
};

// EDGE_SE2 (relative pose, upper-triangular information) or EDGE_SE2_DISTANCE[_WITHIN]
// (distance, information), fields `f` of line `line`.
RawEdge ParseEdge(const std::vector<std::string>& f, const std::string& path, int line) {
  const bool se2 = f[0] == "EDGE_SE2";
  if (f.size() < 3) throw InputError(path, line, f[0] + ": missing vertex ids");
  RawEdge r{Id(f[1], path, line), Id(f[2], path, line), {}};
  if (r.i == r.j) throw InputError(path, line, f[0] + ": edge from a vertex to itself");
  // A distance edge has 2 numbers, or 6 with the lever arms of its ends (anchored ends).
  if (!se2 && f.size() != 5 && f.size() != 9) {
    throw InputError(path, line,
                     f[0] + ": expected 4 fields (id_i id_j distance_m information) or 8 (and " +
                         "the lever arms end_i_x end_i_y end_j_x end_j_y), got " +
                         std::to_string(f.size() - 1));
  }
  const std::vector<double> v = Numbers(f, 3, se2 ? 9 : (f.size() == 9 ? 6 : 2), path, line);
  if (se2) {
    r.edge.type = GraphEdge::Type::kSe2;
    r.edge.i_from_j = Se2(v[0], v[1], v[2]);
    Eigen::Matrix3d& m = r.edge.information;
    m << v[3], v[4], v[5], v[4], v[6], v[7], v[5], v[7], v[8];
    r.edge.family = "g2o";
    return r;
  }
  if (!(v[0] >= 0.0) || !(v[1] > 0.0)) {
    throw InputError(path, line, f[0] + ": need distance >= 0 and info > 0");
  }
  r.edge.type = GraphEdge::Type::kDistance;
  if (f[0] == "EDGE_SE2_DISTANCE_WITHIN") r.edge.form = DistanceForm::kWithin;
  r.edge.distance_m = v[0];
  r.edge.sigma_m = 1.0 / std::sqrt(v[1]);
  if (v.size() == 6) {
    r.edge.end_i_m = Eigen::Vector2d(v[2], v[3]);
    r.edge.end_j_m = Eigen::Vector2d(v[4], v[5]);
  }
  r.edge.family = "g2o-distance";
  return r;
}

// One non-comment line's record into `g`.
void ParseRecord(const std::vector<std::string>& f, const std::string& path, int line,
                 G2oRecords* g) {
  if (f[0] == "VERTEX_SE2") {
    const long long id = Id(f.size() > 1 ? f[1] : "", path, line);
    const std::vector<double> v = Numbers(f, 2, 3, path, line);
    if (g->vertices.count(id)) throw InputError(path, line, "duplicate VERTEX_SE2 " + f[1]);
    g->vertices[id] = Se2(v[0], v[1], v[2]);
    g->ids.insert(id);
  } else if (f[0] == "EDGE_SE2" || f[0] == "EDGE_SE2_DISTANCE" ||
             f[0] == "EDGE_SE2_DISTANCE_WITHIN") {
    g->raw.push_back(ParseEdge(f, path, line));
    g->ids.insert(g->raw.back().i);
    g->ids.insert(g->raw.back().j);
  } else if (f[0] == "FIX") {
    if (f.size() != 2) throw InputError(path, line, "FIX: expected one vertex id");
    g->fixed.insert(Id(f[1], path, line));
  } else {
    throw InputError(path, line, "unsupported record '" + f[0] + "'");
  }
}

G2oRecords ReadRecords(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open file");
  G2oRecords g;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const std::vector<std::string> f = SplitWhitespace(text);
    if (!f.empty() && f[0][0] != '#') ParseRecord(f, path, line, &g);
  }
  if (g.ids.empty()) throw InputError(path, 0, "no vertices or edges");
  return g;
}

// Vertices missing an estimate: compose the edge from the nearest lower id with one.
void FillMissingVertices(const std::string& path, G2oRecords* g) {
  std::map<long long, std::vector<const RawEdge*>> edges_to;
  for (const RawEdge& r : g->raw) {
    edges_to[r.j].push_back(&r);
    edges_to[r.i].push_back(&r);
  }
  auto& vertices = g->vertices;
  for (long long id : g->ids) {
    if (vertices.count(id)) continue;
    const RawEdge* best = nullptr;
    long long best_from = -1;
    for (const RawEdge* r : edges_to[id]) {
      if (r->edge.type != GraphEdge::Type::kSe2) continue;
      const long long other = r->i == id ? r->j : r->i;
      if (other < id && vertices.count(other) && other > best_from) {
        best = r;
        best_from = other;
      }
    }
    if (best == nullptr) {
      if (id == *g->ids.begin()) {
        vertices[id] = Se2::Identity();
        continue;
      }
      throw InputError(
          path, 0,
          "vertex " + std::to_string(id) + " has no VERTEX_SE2 and no EDGE_SE2 from a lower id");
    }
    vertices[id] = best->i == best_from ? vertices[best_from] * best->edge.i_from_j
                                        : vertices[best_from] * best->edge.i_from_j.Inverse();
  }
}

// The graph: nodes in id order (times = ids), edges in file order, the FIX nodes (node 0
// without any).
PoseGraph AssembleGraph(const G2oRecords& g, const std::string& path) {
  PoseGraph graph;
  std::map<long long, int> index;
  for (long long id : g.ids) {
    index[id] = static_cast<int>(graph.times_s.size());
    graph.times_s.push_back(static_cast<double>(id));
    graph.world_from_node.push_back(g.vertices.at(id));
  }
  for (const RawEdge& r : g.raw) {
    GraphEdge e = r.edge;
    e.i = index[r.i];
    e.j = index[r.j];
    graph.edges.push_back(e);
  }
  graph.fixed_nodes.clear();
  for (long long id : g.fixed) {
    if (!index.count(id)) throw InputError(path, 0, "FIX of unknown vertex " + std::to_string(id));
    graph.fixed_nodes.push_back(index[id]);
  }
  if (graph.fixed_nodes.empty()) graph.fixed_nodes.push_back(0);
  return graph;
}

}  // namespace

PoseGraph ReadG2o(const std::string& path) {
  G2oRecords records = ReadRecords(path);
  FillMissingVertices(path, &records);
  return AssembleGraph(records, path);
}

void WriteG2o(const std::string& path, const PoseGraph& graph, G2oIds ids,
              const std::string& comment) {
  std::string out = ids == G2oIds::kNodeIndex
                        ? "# radioslam pose graph. Vertex ids are node indices in time order.\n"
                        : "# radioslam pose graph. Vertex ids are those of the input graph.\n";
  out +=
      "# EDGE_SE2_DISTANCE id_i id_j distance_m information_1_per_m2: a radio distance edge\n"
      "# EDGE_SE2_DISTANCE_WITHIN id_i id_j bound_m information_1_per_m2: a one-sided one\n"
      "# (either with 4 more fields, end_i_x_m end_i_y_m end_j_x_m end_j_y_m: the measured\n"
      "# points in the frames of vertices i and j, when they are not the vertices themselves)\n"
      "# (radioslam extensions; stock g2o does not know these tags and drops these edges).\n";
  std::string line;
  for (char c : comment) {
    line += c;
    if (c == '\n') {
      out += "# " + line;
      line.clear();
    }
  }
  if (!line.empty()) out += "# " + line + "\n";
  const auto id = [&](int k) -> long long {
    return ids == G2oIds::kTimes ? std::llround(graph.times_s.at(k)) : k;
  };
  char buf[512];
  for (size_t k = 0; k < graph.world_from_node.size(); ++k) {
    const Se2& p = graph.world_from_node[k];
    std::snprintf(buf, sizeof(buf), "VERTEX_SE2 %lld %.10g %.10g %.10g\n", id(k), p.x(), p.y(),
                  p.theta());
    out += buf;
  }
  for (int k : graph.fixed_nodes) out += "FIX " + std::to_string(id(k)) + "\n";
  for (const GraphEdge& e : graph.edges) {
    if (e.type == GraphEdge::Type::kSe2) {
      const Eigen::Matrix3d& m = e.information;
      std::snprintf(buf, sizeof(buf),
                    "EDGE_SE2 %lld %lld %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g\n",
                    id(e.i), id(e.j), e.i_from_j.x(), e.i_from_j.y(), e.i_from_j.theta(), m(0, 0),
                    m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2));
    } else {
      const char* tag =
          e.form == DistanceForm::kWithin ? "EDGE_SE2_DISTANCE_WITHIN" : "EDGE_SE2_DISTANCE";
      const int n = std::snprintf(buf, sizeof(buf), "%s %lld %lld %.10g %.10g", tag, id(e.i),
                                  id(e.j), e.distance_m, 1.0 / (e.sigma_m * e.sigma_m));
      if (!e.end_i_m.isZero(0.0) || !e.end_j_m.isZero(0.0)) {
        std::snprintf(buf + n, sizeof(buf) - n, " %.10g %.10g %.10g %.10g", e.end_i_m.x(),
                      e.end_i_m.y(), e.end_j_m.x(), e.end_j_m.y());
      }
      std::strcat(buf, "\n");
    }
    out += buf;
  }
  WriteTextAtomically(path, out);
}

}  // namespace rs
