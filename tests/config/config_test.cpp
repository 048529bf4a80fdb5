#include <gtest/gtest.h>

#include "config/config_yaml.hpp"
#include "core/error.hpp"
#include "test_util.hpp"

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
  const PipelineConfig c = load_pipeline_config(d / "c.yaml", {"registration.max_iterations=9",
                                                               "submaps.split=pings"});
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
  EXPECT_NE(config_error("", {"overlap.nope=1"}).find("'overlap.nope': unknown key"),
            std::string::npos);
  EXPECT_NE(config_error("", {"justakey"}).find("--set expects key=value"), std::string::npos);
  EXPECT_NE(config_error("registration: [1, 2\n").find("c.yaml:"), std::string::npos);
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
