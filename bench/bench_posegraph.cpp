// Pose-graph back-end on the standard 3-D benchmarks (g2o files from the SE-Sync repository):
// for each dataset and objective, the value reached and the wall time of our back-end
// (chordal initialisation + local solves) and, in the same run, of plain Levenberg-Marquardt
// from the file's poses with the settings of Ceres' pose_graph_3d example.
//
//   bench_posegraph [--repeat N] [dataset ...]     (datasets from $BATHYSLAM_DATA/posegraph)
#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "posegraph/g2o_io.hpp"
#include "posegraph/global_solve.hpp"
#include "posegraph/information.hpp"
#include "posegraph/sesync_objective.hpp"

namespace {

using slam::PoseGraph;

// Ceres' example error term, re-derived: left rotation error 2 vec(q_m q_ab^*), translation
// q_a^* (p_b - p_a) - p_m, weighted by the lower Cholesky factor L of the file's information
// (r = L e, so |r|^2 != e^T I e for non-diagonal I).
struct ExampleError {
  Eigen::Vector3d p_m;
  Eigen::Quaterniond q_m;
  slam::Matrix6d L;
  template <typename T>
  bool operator()(const T* pa, const T* qa, const T* pb, const T* qb, T* r) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    using Quat = Eigen::Quaternion<T>;
    const Quat qa_inv = Eigen::Map<const Quat>(qa).conjugate();
    const Quat q_ab = qa_inv * Eigen::Map<const Quat>(qb);
    const Vec3 p_ab = qa_inv * (Eigen::Map<const Vec3>(pb) - Eigen::Map<const Vec3>(pa));
    const Quat dq = q_m.cast<T>() * q_ab.conjugate();
    Eigen::Matrix<T, 6, 1> e;
    e << p_ab - p_m.cast<T>(), T(2) * dq.vec();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> rv(r);
    rv = L.cast<T>() * e;
    return true;
  }
};

struct Run {
  double value = 0, time_s = 0, cpu_s = 0;  ///< objective; wall and process CPU time [s]
  int iterations = 0;
};

// Runs f() `repeat` times on fresh copies of `input`; keeps the fastest (wall) run.
template <class F>
Run best_of(int repeat, const PoseGraph& input, PoseGraph* out, F f) {
  Run best;
  best.time_s = 1e30;
  for (int k = 0; k < repeat; ++k) {
    PoseGraph g = input;
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    Run r = f(g);
    r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.cpu_s = double(std::clock() - c0) / CLOCKS_PER_SEC;
    if (r.time_s < best.time_s) {
      best = r;
      if (out) *out = g;
    }
  }
  return best;
}

ceres::Solver::Options example_solver_options() {
  ceres::Solver::Options o;  // the example sets only these two; the rest are Ceres defaults
  o.max_num_iterations = 200;
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  return o;
}

// Ceres' example from the file's poses; returns the graph it reaches.
Run ceres_example(PoseGraph& g) {
  const size_t n = g.nodes.size();
  std::vector<double> p(3 * n), q(4 * n);
  for (size_t i = 0; i < n; ++i) {
    Eigen::Map<Eigen::Vector3d> pi(&p[3 * i]);
    Eigen::Map<Eigen::Vector4d> qi(&q[4 * i]);
    pi = g.nodes[i].T_world_node.translation();
    qi = Eigen::Quaterniond(g.nodes[i].T_world_node.linear()).coeffs();
  }
  ceres::Problem problem;
  auto* manifold = new ceres::EigenQuaternionManifold;
  for (const slam::PoseGraphEdge& e : g.edges) {
    const int a = g.index_of(e.from), b = g.index_of(e.to);
    const slam::Matrix6d L =
        Eigen::LLT<slam::Matrix6d>(slam::information_to_g2o(e.information)).matrixL();
    auto* cost = new ceres::AutoDiffCostFunction<ExampleError, 6, 3, 4, 3, 4>(
        new ExampleError{e.T_from_to.translation(), Eigen::Quaterniond(e.T_from_to.linear()), L});
    problem.AddResidualBlock(cost, nullptr, &p[3 * a], &q[4 * a], &p[3 * b], &q[4 * b]);
    problem.SetManifold(&q[4 * a], manifold);
    problem.SetManifold(&q[4 * b], manifold);
  }
  problem.SetParameterBlockConstant(&p[0]);  // the example fixes the first pose
  problem.SetParameterBlockConstant(&q[0]);
  ceres::Solver::Summary summary;
  ceres::Solve(example_solver_options(), &problem, &summary);
  for (size_t i = 0; i < n; ++i) {
    g.nodes[i].T_world_node.translation() = Eigen::Map<Eigen::Vector3d>(&p[3 * i]);
    g.nodes[i].T_world_node.linear() =
        Eigen::Quaterniond(Eigen::Map<Eigen::Vector4d>(&q[4 * i])).normalized().toRotationMatrix();
  }
  Run r;
  r.iterations = static_cast<int>(summary.iterations.size()) - 1;
  return r;
}

// Plain LM on one of our objectives from the file's poses, with the example's settings.
Run plain_lm(PoseGraph& g, slam::PoseGraphOptions::Objective objective) {
  slam::PoseGraphOptions o;
  o.dof = slam::PoseGraphOptions::Dof::kSix;
  o.objective = objective;
  o.loss = slam::PoseGraphOptions::Loss::kNone;
  const ceres::Solver::Options ex = example_solver_options();
  o.max_iterations = ex.max_num_iterations;
  o.function_tolerance = ex.function_tolerance;
  o.gradient_tolerance = ex.gradient_tolerance;
  o.parameter_tolerance = ex.parameter_tolerance;
  const slam::PoseGraphSummary s = slam::optimize_pose_graph(g, o);
  return {0, 0, 0, s.iterations};
}

void print_row(const std::string& set, const char* objective, const char* method, const Run& r,
               double f_star, bool timed = true) {
  std::printf("%-15s %-8s %-34s %14.8e", set.c_str(), objective, method, r.value);
  if (f_star > 0)
    std::printf(" %+9.3f%%", 100.0 * (r.value - f_star) / f_star);
  else
    std::printf(" %10s", "");
  if (timed)
    std::printf(" %5d %8.3f %8.3f\n", r.iterations, r.time_s, r.cpu_s);
  else
    std::printf(" %5d %8s %8s\n", r.iterations, "-", "-");
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  std::vector<std::string> sets;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else
      sets.push_back(a);
  }
  if (sets.empty()) sets = {"sphere2500", "torus3D", "parking-garage", "smallGrid3D"};
  const char* env = std::getenv("BATHYSLAM_DATA");
  // bench/CMakeLists.txt passes no data directory: default to ../shared/data beside the tree.
  const std::filesystem::path source_root =
      std::filesystem::path(__FILE__).parent_path().parent_path();
  const std::filesystem::path dir =
      (env ? std::filesystem::path(env) : source_root / ".." / "shared" / "data") / "posegraph";
  const std::map<std::string, double> f_star = {
      {"sphere2500", 1.687e3}, {"torus3D", 2.423e4}, {"parking-garage", 1.263e0}};
  using GObj = slam::GlobalSolveOptions::Objective;
  using PObj = slam::PoseGraphOptions::Objective;

  std::printf(
      "value: ml = g2o chi2, chordal = SE-Sync objective f; gap vs SE-Sync's f* "
      "(given to 3 digits); times: best wall of %d runs and its CPU [s]\n",
      repeat);
  std::printf("%-15s %-8s %-34s %14s %10s %5s %8s %8s\n", "dataset", "obj", "method", "value",
              "gap f*", "iter", "wall_s", "cpu_s");
  for (const std::string& set : sets) {
    const std::filesystem::path file = dir / (set + ".g2o");
    if (!std::filesystem::exists(file)) {
      std::printf("%-15s missing (%s), skipped\n", set.c_str(), file.c_str());
      continue;
    }
    const PoseGraph input = slam::read_g2o(file.string());
    const double fs = f_star.count(set) ? f_star.at(set) : 0;
    auto ours = [](GObj obj) {
      return [obj](PoseGraph& g) {
        slam::GlobalSolveOptions o;
        o.objective = obj;
        const slam::GlobalSolveResult r = slam::solve_pose_graph_globally(g, o);
        return Run{r.final_objective, 0, 0, r.iterations};
      };
    };
    auto lm = [](PObj obj) {
      return [obj](PoseGraph& g) {
        Run r = plain_lm(g, obj);
        r.value = obj == PObj::kG2o ? slam::g2o_chi2(g) : slam::sesync_objective(g);
        return r;
      };
    };
    PoseGraph chordal_opt, example_result;
    print_row(set, "chordal", "ours: chordal init + LM",
              best_of(repeat, input, &chordal_opt, ours(GObj::kChordal)), fs);
    print_row(set, "chordal", "LM from file poses (example setup)",
              best_of(repeat, input, nullptr, lm(PObj::kChordal)), fs);
    const Run ex = best_of(repeat, input, &example_result, ceres_example);
    print_row(set, "chordal", "Ceres example from file poses",
              {slam::sesync_objective(example_result), ex.time_s, ex.cpu_s, ex.iterations}, fs);
    print_row(set, "ml", "ours: chordal init + LM",
              best_of(repeat, input, nullptr, ours(GObj::kMl)), 0);
    slam::GlobalSolveOptions from_opt;  // reference: ml solve started at the chordal optimum
    from_opt.chordal_init = false;
    const slam::GlobalSolveResult ref = slam::solve_pose_graph_globally(chordal_opt, from_opt);
    print_row(set, "ml", "check: ml from the chordal optimum", {ref.g2o_chi2, 0, 0, ref.iterations},
              0, false);
    print_row(set, "ml", "LM from file poses (example setup)",
              best_of(repeat, input, nullptr, lm(PObj::kG2o)), 0);
    print_row(set, "ml", "Ceres example from file poses",
              {slam::g2o_chi2(example_result), ex.time_s, ex.cpu_s, ex.iterations}, 0);
  }
  return 0;
}
