#include "staged/registration_request.hpp"

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/atomic_file.hpp"

namespace slam {
namespace {

constexpr const char* kManifestHeader = "# bathyslam registration manifest";
constexpr int kManifestVersion = 1;

// %.17g: the shortest text that reads back as the same double.
std::string exact(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

void put_request(ByteWriter& w, const RegistrationRequest& q) {
  w.put<std::int32_t>(q.pair.target);
  w.put<std::int32_t>(q.pair.source);
  w.put<double>(q.pair.overlap);
  w.put<std::int32_t>(q.pair.shared_cells);
  w.put_bool(q.pair.consecutive);
  w.put<double>(q.pair.dilation);
  put_pose(w, q.T_target_source_init);
  w.put<double>(q.source_overlap);
  w.put_bool(q.fine_only);
}

RegistrationRequest get_request(ByteCursor& in) {
  RegistrationRequest q;
  q.pair.target = in.get<std::int32_t>("pair target");
  q.pair.source = in.get<std::int32_t>("pair source");
  q.pair.overlap = in.get<double>("pair overlap");
  q.pair.shared_cells = in.get<std::int32_t>("pair shared cells");
  q.pair.consecutive = in.get_bool("pair consecutive flag");
  q.pair.dilation = in.get<double>("pair dilation");
  q.T_target_source_init = get_pose(in, "initial pose");
  q.source_overlap = in.get<double>("source overlap");
  q.fine_only = in.get_bool("fine-only flag");
  return q;
}

std::string request_key(const RegistrationRequest& q) {
  std::ostringstream os;
  os << q.pair.target << " " << q.pair.source << " " << exact(q.pair.overlap) << " "
     << q.pair.shared_cells << " " << q.pair.consecutive << " " << exact(q.pair.dilation) << " "
     << exact(q.source_overlap) << " " << q.fine_only;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) os << " " << exact(q.T_target_source_init.matrix()(r, c));
  return os.str();
}

std::pair<int, int> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  char* end = nullptr;
  auto number = [&](const std::string& s, long& v) {
    if (s.empty() || s.size() > 9) return false;
    v = std::strtol(s.c_str(), &end, 10);
    return *end == '\0' && s.find_first_not_of("0123456789") == std::string::npos;
  };
  long i = -1, n = -1;
  if (slash == std::string::npos || !number(text.substr(0, slash), i) ||
      !number(text.substr(slash + 1), n) || n < 1 || i >= n)
    throw InputError("--shard '" + text +
                     "': expected i/N with 0 <= i < N (shard i of N, counted from 0)");
  return {static_cast<int>(i), static_cast<int>(n)};
}

void write_manifest(const std::filesystem::path& file, const Manifest& m) {
  AtomicFile f(file);
  std::ostream& os = f.stream();
  char id[17];
  std::snprintf(id, sizeof id, "%016" PRIx64, m.plan_id);
  os << kManifestHeader << "\nversion " << kManifestVersion << "\nplan " << id << "\nround "
     << m.round << "\nrequests " << m.requests.size()
     << "\n# index target source overlap shared_cells consecutive dilation source_overlap "
        "fine_only T_target_source_init (3x4, row-major)\n";
  for (std::size_t k = 0; k < m.requests.size(); ++k)
    os << k << " " << request_key(m.requests[k]) << "\n";
  f.commit();
}

Manifest read_manifest(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError::in_file(file.string(), "cannot open (no such manifest?)");
  Manifest m;
  std::string line;
  long no = 0;
  auto fail = [&](const std::string& why) { throw InputError::at_line(file.string(), no, why); };
  auto header = [&](const char* key) {
    ++no;
    if (!std::getline(in, line)) fail(std::string("missing '") + key + "' line (truncated?)");
    std::istringstream ls(line);
    std::string k, value;
    if (!(ls >> k >> value) || k != key) fail(std::string("expected '") + key + " VALUE'");
    return value;
  };
  ++no;
  if (!std::getline(in, line) || line != kManifestHeader)
    fail("not a bathyslam registration manifest (first line '" + std::string(kManifestHeader) +
         "' expected)");
  if (header("version") != std::to_string(kManifestVersion))
    fail("manifest version not " + std::to_string(kManifestVersion));
  const std::string id = header("plan");
  char* end = nullptr;
  m.plan_id = std::strtoull(id.c_str(), &end, 16);
  if (id.size() != 16 || *end != '\0') fail("plan id '" + id + "' is not 16 hex digits");
  const std::string round = header("round");
  m.round = std::atoi(round.c_str());
  if (round.find_first_not_of("0123456789") != std::string::npos) fail("bad round");
  const std::string count = header("requests");
  if (count.empty() || count.find_first_not_of("0123456789") != std::string::npos)
    fail("bad request count");
  const std::size_t n = std::stoull(count);
  while (std::getline(in, line)) {
    ++no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::size_t index;
    RegistrationRequest q;
    int consecutive = 0, fine = 0;
    ls >> index >> q.pair.target >> q.pair.source >> q.pair.overlap >> q.pair.shared_cells >>
        consecutive >> q.pair.dilation >> q.source_overlap >> fine;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) ls >> q.T_target_source_init.matrix()(r, c);
    std::string extra;
    if (!ls || (ls >> extra) || index != m.requests.size())
      fail("expected request " + std::to_string(m.requests.size()) +
           ": 21 fields (index target source overlap shared_cells consecutive dilation "
           "source_overlap fine_only and 12 pose values)");
    q.pair.consecutive = consecutive != 0;
    q.fine_only = fine != 0;
    m.requests.push_back(q);
  }
  if (m.requests.size() != n)
    fail("the header says " + std::to_string(n) + " requests, the file has " +
         std::to_string(m.requests.size()) + " (truncated?)");
  return m;
}

}  // namespace slam
