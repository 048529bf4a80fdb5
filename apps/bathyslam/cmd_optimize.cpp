// bathyslam optimize --g2o IN.g2o --out OUT.g2o [--objective ml|chordal] [--init chordal|none]
//                    [--config FILE]
// Optimises a g2o 3-D pose graph (VERTEX_SE3:QUAT / EDGE_SE3:QUAT / FIX) with the project's
// back-end and reports initial and final cost, g2o's chi2, SE-Sync's objective, iterations
// and time.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "config/config_yaml.hpp"
#include "core/error.hpp"
#include "posegraph/g2o_io.hpp"
#include "posegraph/global_solve.hpp"
#include "posegraph/sesync_objective.hpp"

namespace bathyslam_app {
namespace {

struct OptimizeArgs {
  std::string in, out, objective = "ml", init = "chordal", config;
};

void print_report(const std::string& in, const slam::PoseGraph& g, const OptimizeArgs& a,
                  double chi2_0, double f_0, const slam::GlobalSolveResult& r) {
  int fixed = 0;
  for (const slam::PoseGraphNode& n : g.nodes) fixed += n.fixed;
  std::printf("input        %s: %zu vertices, %zu edges, %d fixed\n", in.c_str(), g.nodes.size(),
              g.edges.size(), fixed);
  std::printf("objective    %s%s\n", a.objective.c_str(),
              a.objective == "ml" ? " (full information, g2o's error)"
                                  : " (SE-Sync's isotropic kappa, tau; chordal distance)");
  if (r.init.ok)
    std::printf("init         chordal relaxation, %d component(s), %.3f s\n", r.init.num_components,
                r.init.time_s);
  else
    std::printf("init         poses of the file\n");
  std::printf("%-12s %16s %16s\n", "", "initial", "final");
  std::printf("%-12s %16.9e %16.9e\n", "g2o chi2", chi2_0, r.g2o_chi2);
  std::printf("%-12s %16.9e %16.9e\n", "SE-Sync f", f_0, r.sesync_f);
  auto stage = [](const char* name, const slam::PoseGraphSummary& s) {
    if (s.iterations == 0 && s.message.empty()) return;
    std::printf("stage %-7s cost %.9e -> %.9e, %d iterations, %.3f s: %s\n", name, s.initial_cost,
                s.final_cost, s.iterations, s.time_s, s.message.c_str());
  };
  stage("chordal", r.chordal_solve);
  stage("ml", r.ml_solve);
  std::printf("iterations   %d\ntime         %.3f s\nconverged    %s\n", r.iterations, r.time_s,
              r.converged ? "yes" : "no");
}

RegisterCommand reg(
    "optimize", "Optimise a g2o 3-D pose graph (ml or SE-Sync's chordal objective)",
    [](CLI::App& sub) {
      auto a = std::make_shared<OptimizeArgs>();
      sub.add_option("--g2o", a->in, "input g2o file")->required();
      sub.add_option("--out", a->out, "output g2o file (written only on success)")->required();
      sub.add_option("--objective", a->objective, "ml (default) or chordal")
          ->check(CLI::IsMember({"ml", "chordal"}));
      sub.add_option("--init", a->init, "chordal (default): chordal relaxation; none: file's poses")
          ->check(CLI::IsMember({"chordal", "none"}));
      sub.add_option("--config", a->config,
                     "pipeline YAML; its graph: section (loss, loss_scale, max_iterations, "
                     "function_tolerance) replaces the defaults (no robust loss)");
      return [a]() {
        slam::GlobalSolveOptions options;
        if (!a->config.empty()) {
          const slam::PoseGraphOptions g =
              slam::with_threads(slam::load_pipeline_config(a->config)).graph;
          options.solver.loss = g.loss;
          options.solver.loss_scale = g.loss_scale;
          options.solver.max_iterations = g.max_iterations;
          options.solver.function_tolerance = g.function_tolerance;
          if (g.dof != slam::PoseGraphOptions::Dof::kSix)
            std::cerr
                << "bathyslam optimize: graph.dof ignored, g2o SE3 graphs are solved in 6-DOF\n";
        }
        options.objective = a->objective == "ml" ? slam::GlobalSolveOptions::Objective::kMl
                                                 : slam::GlobalSolveOptions::Objective::kChordal;
        options.chordal_init = a->init == "chordal";
        std::error_code ec;
        if (std::filesystem::equivalent(a->in, a->out, ec) || a->in == a->out)
          throw slam::InputError::in_file(a->out, "--out is the input file; choose another name");
        slam::G2oReadReport read;
        slam::PoseGraph graph = slam::read_g2o(a->in, &read);
        if (read.repaired_information > 0)
          std::cerr << "bathyslam optimize: warning: " << a->in << ": " << read.repaired_information
                    << " edge(s) with an information matrix that is not positive definite (first "
                       "at line "
                    << read.first_repaired_line
                    << "): translation-rotation cross terms dropped, blocks kept\n";
        const double chi2_0 = slam::g2o_chi2(graph), f_0 = slam::sesync_objective(graph);
        const slam::GlobalSolveResult r = slam::solve_pose_graph_globally(graph, options);
        bool finite = std::isfinite(r.g2o_chi2);
        for (const slam::PoseGraphNode& n : graph.nodes)
          finite = finite && n.T_world_node.matrix().allFinite();
        print_report(a->in, graph, *a, chi2_0, f_0, r);
        if (!r.converged || !finite) {  // the help promises: written only on success
          std::printf("not written  %s (%s)\n", a->out.c_str(),
                      finite ? "did not converge" : "the solution is not finite");
          return 3;
        }
        slam::write_g2o(graph, a->out);
        std::printf("wrote        %s\n", a->out.c_str());
        return 0;
      };
    });

}  // namespace
}  // namespace bathyslam_app
