#include "pipeline/pipeline.hpp"

#include <chrono>
#include <filesystem>

#include "pipeline/incremental_mapper.hpp"

namespace slam {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Where run_stages may move data out of memory (none of it changes an answer).
struct Scratch {
  std::filesystem::path parent;  ///< of the truth clouds' store; empty: $TMPDIR
  Survey* releasable = nullptr;  ///< the survey, whose beams go as the submaps take them
};

// run_pipeline's stages; `submaps` null: built here. False if `source` stopped at a batch.
bool run_stages(const Survey& survey, const PipelineConfig& cfg, const Log& log, SubmapSet* submaps,
                RegistrationSource* source, PipelineResult& result,
                const std::function<double(double, double)>& seabed, const Scratch& scratch) {
  const auto t_start = Clock::now();
  IncrementalMapper mapper(survey, cfg, log, source, scratch.parent);
  StageTimes& times = mapper.times();
  auto t0 = Clock::now();
  if (submaps)
    mapper.use_submaps(std::move(*submaps));
  else
    mapper.build_submaps(scratch.releasable);  // releasing the beams as the clouds take them
  times.submaps = since(t0);

  t0 = Clock::now();
  mapper.find_pairs();
  times.pairs = since(t0);

  t0 = Clock::now();
  if (!mapper.register_incrementally() || !mapper.refinement_passes()) return false;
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
  result = mapper.take_result();
  return true;
}

}  // namespace

PipelineResult run_pipeline(const Survey& survey, const PipelineConfig& cfg, const Log& log,
                            const std::function<double(double, double)>& seabed) {
  PipelineResult result;
  run_stages(survey, cfg, log, nullptr, nullptr, result, seabed, {});
  return result;
}

PipelineResult run_pipeline_releasing(Survey& survey, const PipelineConfig& cfg, const Log& log,
                                      const std::function<double(double, double)>& seabed,
                                      const std::filesystem::path& scratch_parent) {
  PipelineResult result;
  run_stages(survey, cfg, log, nullptr, nullptr, result, seabed, {scratch_parent, &survey});
  return result;
}

bool run_pipeline_on(const Survey& survey, const PipelineConfig& cfg, const Log& log,
                     SubmapSet submaps, RegistrationSource& source, PipelineResult& result,
                     const std::function<double(double, double)>& seabed) {
  return run_stages(survey, cfg, log, &submaps, &source, result, seabed, {});
}

}  // namespace slam
