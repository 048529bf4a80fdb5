#include "staged/work_dir.hpp"

#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "config/config_yaml.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace slam {
namespace fs = std::filesystem;
namespace {

constexpr const char* kPlanHeader = "# bathyslam work directory";
constexpr int kPlanVersion = 1;

}  // namespace

fs::path plan_file(const fs::path& work) { return work / "plan.txt"; }
fs::path config_file(const fs::path& work) { return work / "config.yaml"; }

fs::path round_dir(const fs::path& work, int round) {
  char name[16];
  std::snprintf(name, sizeof name, "%05d", round);
  return work / "rounds" / name;
}
fs::path manifest_file(const fs::path& work, int round) {
  return round_dir(work, round) / "manifest.txt";
}
fs::path shard_file(const fs::path& work, int round, int shard, int shards) {
  return round_dir(work, round) /
         ("shard_" + std::to_string(shard) + "_of_" + std::to_string(shards) + ".bin");
}

void write_plan(const fs::path& work, const PlanRecord& p) {
  AtomicFile f(plan_file(work));
  char id[17];
  std::snprintf(id, sizeof id, "%016" PRIx64, p.plan_id);
  std::ostream& os = f.stream();
  os << kPlanHeader << "\nversion " << kPlanVersion << "\nplan " << id << "\nsubmaps " << p.submaps
     << "\ntruth " << p.truth << "\nspikes_removed " << p.spikes_removed << "\nfilters "
     << p.filters.stages.size() << "\n";
  for (const FilterStageReport& s : p.filters.stages)
    os << "filter " << s.stage << " " << s.removed << " " << s.moved << " " << s.seconds << "\n";
  os << "survey " << p.survey << "\n";  // last: the rest of the line, spaces included
  f.commit();
}

PlanRecord read_plan(const fs::path& work) {
  const fs::path file = plan_file(work);
  if (!fs::is_directory(work))
    throw InputError::in_file(work.string(), "no such work directory (run bathyslam plan first)");
  std::ifstream in(file);
  if (!in) throw InputError::in_file(file.string(), "cannot open (not a work directory of plan?)");
  PlanRecord p;
  std::string line;
  long no = 0;
  auto fail = [&](const std::string& why) { throw InputError::at_line(file.string(), no, why); };
  auto next = [&](const char* key) {
    ++no;
    if (!std::getline(in, line)) fail(std::string("missing '") + key + "' line (truncated?)");
    std::istringstream ls(line);
    std::string k;
    if (!(ls >> k) || k != key) fail(std::string("expected '") + key + " ...'");
    return ls;
  };
  ++no;
  if (!std::getline(in, line) || line != kPlanHeader)
    fail(std::string("not a plan file (first line '") + kPlanHeader + "' expected)");
  int version = 0;
  if (!(next("version") >> version) || version != kPlanVersion)
    fail("plan version not " + std::to_string(kPlanVersion));
  std::string id;
  next("plan") >> id;
  char* end = nullptr;
  p.plan_id = std::strtoull(id.c_str(), &end, 16);
  if (id.size() != 16 || *end != '\0') fail("plan id '" + id + "' is not 16 hex digits");
  if (!(next("submaps") >> p.submaps) || p.submaps < 1) fail("bad submap count");
  int truth = 0;
  if (!(next("truth") >> truth)) fail("bad truth flag");
  p.truth = truth != 0;
  if (!(next("spikes_removed") >> p.spikes_removed)) fail("bad spike count");
  std::size_t n = 0;
  if (!(next("filters") >> n) || n > 64) fail("bad filter count");
  for (std::size_t i = 0; i < n; ++i) {
    FilterStageReport s;
    if (!(next("filter") >> s.stage >> s.removed >> s.moved >> s.seconds)) fail("bad filter line");
    p.filters.stages.push_back(s);
  }
  next("survey");
  p.survey = line.size() > 7 ? line.substr(7) : std::string();
  if (p.survey.empty()) fail("empty survey path");
  return p;
}

WorkConfig read_work_config(const fs::path& work) {
  WorkConfig c;
  c.config = load_pipeline_config(config_file(work));
  std::ifstream in(config_file(work));
  std::string line;
  std::getline(in, line);  // "# resolved configuration ..." (run_outputs writes it again)
  while (std::getline(in, line) && !line.empty() && line[0] == '#') c.comment += line + "\n";
  return c;
}

int latest_round(const fs::path& work) {
  int r = -1;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(work / "rounds", ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() == 5 && name.find_first_not_of("0123456789") == std::string::npos &&
        fs::exists(e.path() / "manifest.txt"))
      r = std::max(r, std::stoi(name));
  }
  if (r < 0) throw InputError::in_file((work / "rounds").string(), "no round manifest (run plan)");
  for (int i = 0; i < r; ++i)
    if (!fs::exists(manifest_file(work, i)))
      throw InputError::in_file(manifest_file(work, i).string(),
                                "missing (rounds must be contiguous)");
  return r;
}

std::vector<fs::path> round_shard_files(const fs::path& work, int round) {
  std::map<int, std::vector<int>> by_count;  // N -> shards present
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(round_dir(work, round), ec)) {
    int i = -1, n = -1;
    char tail = 0;
    const std::string name = e.path().filename().string();
    if (std::sscanf(name.c_str(), "shard_%d_of_%d.bi%c", &i, &n, &tail) == 3 && tail == 'n' &&
        name == shard_file(work, round, i, n).filename().string())
      by_count[n].push_back(i);
  }
  const std::string where = round_dir(work, round).string();
  if (by_count.empty())
    throw InputError::in_file(where, "no shard results (run register-pairs --shard i/N first)");
  if (by_count.size() > 1)
    throw InputError::in_file(where, "shard files of " + std::to_string(by_count.begin()->first) +
                                         " and " + std::to_string(by_count.rbegin()->first) +
                                         " shards lie side by side; remove one split");
  const int n = by_count.begin()->first;
  std::vector<bool> have(n, false);
  for (int i : by_count.begin()->second)
    if (i >= 0 && i < n) have[i] = true;
  std::vector<fs::path> files;
  for (int i = 0; i < n; ++i) {
    if (!have[i])
      throw InputError::in_file(shard_file(work, round, i, n).string(),
                                "missing: shard " + std::to_string(i) + "/" + std::to_string(n) +
                                    " of round " + std::to_string(round) +
                                    " has not been registered (register-pairs --shard " +
                                    std::to_string(i) + "/" + std::to_string(n) + ")");
    files.push_back(shard_file(work, round, i, n));
  }
  return files;
}

}  // namespace slam
