// bathyslam register-pairs --work W --shard i/N [--threads T]
#include <iostream>

#include "command.hpp"
#include "core/progress.hpp"
#include "staged/registration_request.hpp"
#include "staged/stages.hpp"

namespace bathyslam_app {
namespace {

struct ShardArgs {
  std::string work, shard;
  int threads = 0;
  bool quiet = false;
};

RegisterCommand reg(
    "register-pairs",
    "Staged run, step 2: register shard i of N of the current round's pairs into its own file "
    "(re-running a shard writes the same file)",
    [](CLI::App& sub) {
      auto a = std::make_shared<ShardArgs>();
      sub.add_option("--work", a->work, "work directory written by plan")->required();
      sub.add_option("--shard", a->shard,
                     "i/N: this process registers the requests with index mod N == i "
                     "(0 <= i < N)")
          ->required();
      sub.add_option("--threads", a->threads,
                     "threads for the registrations (default: num_threads of the plan's "
                     "configuration; answers do not depend on it)")
          ->check(CLI::Range(1, slam::kMaxThreads));
      sub.add_flag("--quiet", a->quiet, "print nothing but errors");
      return [a]() {
        const auto [shard, shards] = slam::parse_shard(a->shard);
        slam::set_progress_style(slam::progress_style_for_stderr(a->quiet));
        const slam::ShardOutcome o = slam::register_shard_stage(
            a->work, shard, shards, a->threads, [q = a->quiet](const std::string& s) {
              if (!q) slam::progress_message(s);
            });
        if (!a->quiet)
          std::cout << "round " << o.round << ", shard " << shard << "/" << shards << ": "
                    << o.registered << " of " << o.round_requests << " registrations written to "
                    << o.file.string() << "\n";
        return 0;
      };
    });

}  // namespace
}  // namespace bathyslam_app
