// libFuzzer entry for the g2o reader: parse arbitrary text, then write and re-read the graph.
// An InputError is a valid outcome; a crash, a sanitizer report, or a graph that does not
// survive its own writer is a bug.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "posegraph/g2o_io.hpp"
#include "posegraph/information.hpp"

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    slam::G2oReadReport report;
    const slam::PoseGraph g = slam::parse_g2o(in, "fuzz-input", &report);
    for (const slam::PoseGraphEdge& e : g.edges) check(slam::is_valid_information(e.information));
    std::stringstream text;
    slam::write_g2o(g, text);
    const slam::PoseGraph back = slam::parse_g2o(text, "written");
    check(back.nodes.size() == g.nodes.size() && back.edges.size() == g.edges.size());
  } catch (const slam::InputError&) {
  }
  return 0;
}
