#pragma once
// g2o pose-graph files (VERTEX_SE3:QUAT, EDGE_SE3:QUAT, FIX) and g2o's chi2.
//
// g2o writes the information over (t, vec(q)); ours is over (t, log R) and the two are
// converted exactly on read and write (posegraph/information.hpp). Edges whose ids differ by
// one are read as odometry, all others as loop closures (is_loop).
#include <iosfwd>
#include <string>

#include "posegraph/pose_graph.hpp"

namespace slam {

/// What reading repaired: edges whose 6x6 information is not positive definite although its
/// translation and rotation 3x3 blocks are; their cross terms are dropped (block-diagonal
/// information, what SE-Sync uses of an edge).
struct G2oReadReport {
  long repaired_information = 0;  ///< edges repaired
  long first_repaired_line = 0;   ///< line of the first, 0 if none
};

/// Reads a g2o file. Throws InputError "FILE:LINE: ..." on an unknown tag, a missing or
/// non-finite field, a duplicate vertex, an edge or FIX naming a missing vertex, a quaternion
/// whose norm is off 1 by more than 1e-4, or information that is not symmetric, or whose
/// translation or rotation block is not positive definite (no repair makes it usable).
PoseGraph read_g2o(const std::string& path, G2oReadReport* report = nullptr);
/// The same from a stream; `name` is used in error messages.
PoseGraph parse_g2o(std::istream& in, const std::string& name, G2oReadReport* report = nullptr);

/// Writes vertices, edges (information in g2o's convention) and FIX lines with 17 significant
/// digits, through a temporary file renamed into place. Disabled edges are written too.
void write_g2o(const PoseGraph& graph, const std::string& path);
void write_g2o(const PoseGraph& graph, std::ostream& out);

/// chi2 as g2o computes it: sum over enabled edges of e^T I e, e = (t_err, vec(q_err)) with
/// q_err.w >= 0 and I the information in g2o's convention.
double g2o_chi2(const PoseGraph& graph);

}  // namespace slam
