#include "pipeline/pipeline.hpp"

#include <chrono>

#include "pipeline/incremental_mapper.hpp"

namespace slam {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

PipelineResult run_pipeline(const Survey& survey, const PipelineConfig& cfg, const Log& log,
                            const std::function<double(double, double)>& seabed) {
  const auto t_start = Clock::now();
  IncrementalMapper mapper(survey, cfg, log);
  StageTimes& times = mapper.times();
  auto t0 = Clock::now();
  mapper.build_submaps();
  times.submaps = since(t0);

  t0 = Clock::now();
  mapper.find_pairs();
  times.pairs = since(t0);

  t0 = Clock::now();
  mapper.register_incrementally();
  mapper.refinement_passes();
  times.registration = since(t0);
  mapper.inject_wrong_loops();

  t0 = Clock::now();
  mapper.solve_and_check();
  mapper.correct_navigation();
  times.graph = since(t0);
  mapper.refine_trajectory();  // refinement.enabled: the trajectory at ping resolution (refine/)

  t0 = Clock::now();
  mapper.evaluate(seabed);
  times.evaluation = since(t0);

  t0 = Clock::now();
  mapper.estimate_uncertainty(seabed);  // 6. THU/TVU, grid, S-44 (uncertainty.enabled)
  times.uncertainty = since(t0);
  times.total = since(t_start);
  return mapper.take_result();
}

}  // namespace slam
