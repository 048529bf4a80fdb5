#include "posegraph/g2o_io.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "posegraph/information.hpp"

namespace slam {
namespace {

constexpr double kQuaternionNormTolerance = 1e-4;

struct LineReader {
  const std::string& name;
  long line;
  std::vector<std::string> tokens;

  InputError error(const std::string& what) const { return InputError::at_line(name, line, what); }

  void expect_count(size_t n, const std::string& tag) const {
    if (tokens.size() != n)
      throw error(tag + " needs " + std::to_string(n - 1) + " values, found " +
                  std::to_string(tokens.size() - 1));
  }
  double number(size_t i) const {
    const char* s = tokens[i].c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !std::isfinite(v))
      throw error("field " + std::to_string(i) + " '" + tokens[i] + "' is not a finite number");
    return v;
  }
  int id(size_t i) const {
    const char* s = tokens[i].c_str();
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE || v < 0 || v > 2147483647L)
      throw error("field " + std::to_string(i) + " '" + tokens[i] + "' is not a vertex id");
    return static_cast<int>(v);
  }
  // x y z qx qy qz qw starting at field i.
  Eigen::Isometry3d pose(size_t i) const {
    Eigen::Quaterniond q(number(i + 6), number(i + 3), number(i + 4), number(i + 5));
    if (std::abs(q.norm() - 1.0) > kQuaternionNormTolerance) {
      std::ostringstream m;
      m << "quaternion norm " << q.norm() << " is not 1";
      throw error(m.str());
    }
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(number(i), number(i + 1), number(i + 2));
    return T;
  }
};

void write_pose(std::ostream& out, const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d& t = T.translation();
  out << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z()
      << ' ' << q.w();
}

}  // namespace

PoseGraph parse_g2o(std::istream& in, const std::string& name, G2oReadReport* report) {
  PoseGraph g;
  std::unordered_map<int, size_t> index;
  std::vector<long> edge_lines;
  std::vector<std::pair<int, long>> fixes;
  std::string text;
  LineReader r{name, 0, {}};
  while (std::getline(in, text)) {
    ++r.line;
    std::istringstream ss(text);
    r.tokens.clear();
    for (std::string t; ss >> t;) r.tokens.push_back(t);
    if (r.tokens.empty() || r.tokens[0][0] == '#') continue;
    const std::string& tag = r.tokens[0];
    if (tag == "VERTEX_SE3:QUAT") {
      r.expect_count(9, tag);
      PoseGraphNode n;
      n.id = r.id(1);
      n.T_world_node = r.pose(2);
      if (!index.emplace(n.id, g.nodes.size()).second)
        throw r.error("duplicate vertex " + std::to_string(n.id));
      g.nodes.push_back(n);
    } else if (tag == "EDGE_SE3:QUAT") {
      r.expect_count(31, tag);
      PoseGraphEdge e;
      e.from = r.id(1);
      e.to = r.id(2);
      if (e.from == e.to)
        throw r.error("edge from vertex " + std::to_string(e.from) + " to itself");
      e.T_from_to = r.pose(3);
      Matrix6d I;
      for (int row = 0, k = 10; row < 6; ++row)
        for (int col = row; col < 6; ++col, ++k) I(row, col) = I(col, row) = r.number(k);
      if (!is_valid_information(I)) {
        // Indefinite cross terms with usable diagonal blocks: keep the blocks.
        const Matrix6d B = block_diagonal_information(I);
        if (!is_valid_information(B))
          throw r.error(
              "information matrix is not positive definite, nor are its translation and "
              "rotation blocks");
        I = B;
        if (report && report->repaired_information++ == 0) report->first_repaired_line = r.line;
      }
      e.information = information_from_g2o(I);
      e.is_loop = std::abs(e.to - e.from) != 1;
      e.label = "g2o " + std::to_string(e.from) + "-" + std::to_string(e.to);
      g.edges.push_back(e);
      edge_lines.push_back(r.line);
    } else if (tag == "FIX") {
      if (r.tokens.size() < 2) throw r.error("FIX needs at least one vertex id");
      for (size_t i = 1; i < r.tokens.size(); ++i) fixes.emplace_back(r.id(i), r.line);
    } else {
      throw r.error("unknown tag '" + tag + "' (expected VERTEX_SE3:QUAT, EDGE_SE3:QUAT or FIX)");
    }
  }
  if (in.bad()) throw InputError::in_file(name, "read error");
  for (size_t k = 0; k < g.edges.size(); ++k)
    for (int id : {g.edges[k].from, g.edges[k].to})
      if (!index.count(id))
        throw InputError::at_line(name, edge_lines[k],
                                  "edge refers to missing vertex " + std::to_string(id));
  for (const auto& [id, line] : fixes) {
    const auto it = index.find(id);
    if (it == index.end())
      throw InputError::at_line(name, line, "FIX of missing vertex " + std::to_string(id));
    g.nodes[it->second].fixed = true;
  }
  if (g.nodes.empty()) throw InputError::in_file(name, "no VERTEX_SE3:QUAT lines");
  return g;
}

PoseGraph read_g2o(const std::string& path, G2oReadReport* report) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError::in_file(path, "is a directory");
  std::ifstream in(path);
  if (!in) throw InputError::in_file(path, "cannot open");
  return parse_g2o(in, path, report);
}

void write_g2o(const PoseGraph& graph, std::ostream& out) {
  out << std::setprecision(17);
  for (const PoseGraphNode& n : graph.nodes) {
    out << "VERTEX_SE3:QUAT " << n.id << ' ';
    write_pose(out, n.T_world_node);
    out << '\n';
  }
  for (const PoseGraphEdge& e : graph.edges) {
    out << "EDGE_SE3:QUAT " << e.from << ' ' << e.to << ' ';
    write_pose(out, e.T_from_to);
    const Matrix6d I = information_to_g2o(e.information);
    for (int row = 0; row < 6; ++row)
      for (int col = row; col < 6; ++col) out << ' ' << I(row, col);
    out << '\n';
  }
  for (const PoseGraphNode& n : graph.nodes)
    if (n.fixed) out << "FIX " << n.id << '\n';
}

void write_g2o(const PoseGraph& graph, const std::string& path) {
  AtomicFile file(path);
  write_g2o(graph, file.stream());
  file.commit();
}

double g2o_chi2(const PoseGraph& graph) {
  double chi2 = 0;
  for (const PoseGraphEdge& e : graph.edges) {
    if (!e.enabled) continue;
    const int a = graph.index_of(e.from), b = graph.index_of(e.to);
    if (a < 0 || b < 0) throw std::invalid_argument("g2o_chi2: edge refers to an unknown node");
    const Eigen::Isometry3d T_err =
        e.T_from_to.inverse() * graph.nodes[a].T_world_node.inverse() * graph.nodes[b].T_world_node;
    Eigen::Quaterniond q(T_err.linear());
    q.normalize();
    if (q.w() < 0) q.coeffs() *= -1;
    Vector6d v;
    v << T_err.translation(), q.vec();
    chi2 += v.dot(information_to_g2o(e.information) * v);
  }
  return chi2;
}

}  // namespace slam
