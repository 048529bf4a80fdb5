#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "config/config_yaml.hpp"
#include "core/error.hpp"
#include "support/test_util.hpp"

namespace slam {
namespace {

using slam_test::TempDir;
using slam_test::write_file;

std::string config_error(const std::string& yaml, const std::vector<std::string>& set = {}) {
  TempDir d;
  write_file(d / "c.yaml", yaml);
  try {
    load_pipeline_config(d / "c.yaml", set);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Config, ShippedConfigsLoad) {
  for (const char* name : {"pockmarks.yaml", "pipeline.yaml"}) {
    const PipelineConfig c =
        load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) + "/configs/" + name);
    EXPECT_TRUE(registration_method_available(c.registration.method)) << name;
  }
}

TEST(Config, ReadsValuesAndOverrides) {
  TempDir d;
  write_file(d / "c.yaml", "registration:\n  method: icp\n  max_iterations: 7\ngraph:\n  dof: 6\n");
  const PipelineConfig c =
      load_pipeline_config(d / "c.yaml", {"registration.max_iterations=9", "submaps.split=pings"});
  EXPECT_EQ(c.registration.method, RegistrationMethod::kIcp);
  EXPECT_EQ(c.registration.max_iterations, 9);
  EXPECT_EQ(c.submaps.split, SubmapSplit::kPings);
  EXPECT_EQ(c.graph.dof, PoseGraphOptions::Dof::kSix);
}

TEST(Config, UnknownKeysAndBadValuesNameTheKey) {
  EXPECT_NE(config_error("registration:\n  methd: icp\n").find("'registration.methd': unknown key"),
            std::string::npos);
  EXPECT_NE(config_error("bogus: 1\n").find("'bogus': unknown key"), std::string::npos);
  EXPECT_NE(config_error("registration:\n  max_iterations: lots\n")
                .find("'registration.max_iterations': bad value"),
            std::string::npos);
  EXPECT_NE(config_error("graph:\n  dof: 5\n").find("'graph.dof'"), std::string::npos);
  EXPECT_NE(config_error("graph:\n  deviation_prior: -1\n").find("'graph.deviation_prior'"),
            std::string::npos);
  EXPECT_NE(config_error("", {"graph.scale_prior=-0.1"}).find("'graph.scale_prior'"),
            std::string::npos);
  EXPECT_NE(config_error("", {"overlap.nope=1"}).find("'overlap.nope': unknown key"),
            std::string::npos);
  EXPECT_NE(config_error("", {"justakey"}).find("--set expects key=value"), std::string::npos);
  EXPECT_NE(config_error("registration: [1, 2\n").find("c.yaml:"), std::string::npos);
}

// The spike stage's settings live under filters.spike; the stage runs iff it is in
// filters.order. The old top-level section is refused with where it went.
TEST(Config, SpikeSettingsAreAFiltersSection) {
  TempDir d;
  write_file(d / "c.yaml", "filters:\n  order: [gates, spike]\n  spike:\n    k_mad: 4.5\n");
  const PipelineConfig c = load_pipeline_config(d / "c.yaml", {"filters.spike.cell_size=3"});
  EXPECT_EQ(c.filters.spike.k_mad, 4.5);
  EXPECT_EQ(c.filters.spike.cell_size, 3.0);
  EXPECT_NE(config_error("spike_filter:\n  k_mad: 4\n").find("moved to filters.spike"),
            std::string::npos);
  EXPECT_NE(config_error("filters:\n  spike:\n    enabled: false\n")
                .find("'filters.spike.enabled': unknown key"),
            std::string::npos);
  EXPECT_NE(config_error("filters:\n  spike:\n    k_mad: 0\n").find("filters.spike.k_mad"),
            std::string::npos);
}

TEST(Config, ResolvedYamlReadsBackIdentically) {
  PipelineConfig a;
  a.registration.method = RegistrationMethod::kPointToPlane;
  a.overlap.min_overlap = 0.33;
  a.graph.dof = PoseGraphOptions::Dof::kSix;
  TempDir d;
  write_file(d / "r.yaml", pipeline_config_yaml(a));
  const PipelineConfig b = load_pipeline_config(d / "r.yaml");
  EXPECT_EQ(pipeline_config_yaml(a), pipeline_config_yaml(b));
}

}  // namespace
}  // namespace slam

namespace slam {
namespace {

// The keys docs/configuration.md documents: the first cell of every "| key | default | unit |
// meaning |" table, under the section of its "## name" heading and, inside a section, the
// block a line opening with a dotted `section.block` introduces. A cell may name several keys
// (`min_range`, `max_range`) or a key relative to the section (`voxel.size`).
std::set<std::string> documented_keys(const std::string& text) {
  std::set<std::string> keys;
  std::istringstream in(text);
  std::string line, section, block;
  bool in_table = false;
  const std::regex name("`([a-z0-9_.]+)`");
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) {
      section = line.substr(3);
      block.clear();
      in_table = false;
      if (section == "top level") section.clear();
      if (section.find(' ') != std::string::npos) section = "-";  // prose sections
      continue;
    }
    if (line.rfind("| key | default | unit | meaning |", 0) == 0) {
      in_table = true;
      continue;
    }
    if (line.empty() || line[0] != '|') in_table = false;
    if (!in_table) {
      std::smatch m;
      if (!section.empty() &&
          std::regex_search(line, m, std::regex("^`(" + section + "\\.[a-z0-9_]+)`")))
        block = m[1];
      continue;
    }
    if (line.rfind("|---", 0) == 0 || section == "-") continue;
    const std::string first = line.substr(1, line.find('|', 1) - 1);
    for (std::sregex_iterator it(first.begin(), first.end(), name), end; it != end; ++it) {
      const std::string k = (*it)[1];
      const std::string base = k.find('.') != std::string::npos || block.empty() ? section : block;
      keys.insert(base.empty() ? k : base + "." + k);
    }
  }
  return keys;
}

TEST(Config, DocumentationListsExactlyTheKeysTheLoaderKnows) {
  std::ifstream f(std::string(BATHYSLAM_SOURCE_DIR) + "/docs/configuration.md");
  ASSERT_TRUE(f) << "docs/configuration.md";
  std::stringstream ss;
  ss << f.rdbuf();
  const std::set<std::string> documented = documented_keys(ss.str());
  const std::vector<std::string> known_list = pipeline_config_keys();
  const std::set<std::string> known(known_list.begin(), known_list.end());
  EXPECT_GT(known.size(), 150u);
  for (const std::string& k : known)
    EXPECT_TRUE(documented.count(k)) << k << " is not in docs/configuration.md";
  for (const std::string& k : documented)
    EXPECT_TRUE(known.count(k)) << k << " is documented but not read";
  // Every key round-trips through the loader (so the list is the loader's, not a copy).
  for (const std::string& k : known_list)
    EXPECT_NE(
        pipeline_config_yaml(load_pipeline_config("", {})).find(k.substr(k.rfind('.') + 1) + ":"),
        std::string::npos)
        << k;
}

}  // namespace
}  // namespace slam
