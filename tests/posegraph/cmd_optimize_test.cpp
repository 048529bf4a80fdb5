// `bathyslam optimize` end to end: a good file is optimised and written; damaged input gives
// an error naming the line, exit code 2, and no output file.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "posegraph/data_dir.hpp"
#include "posegraph/g2o_io.hpp"

namespace slam {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int code = -1;
  std::string out;
};

Outcome run(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(BATHYSLAM_BIN) + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  o.out = ss.str();
  return o;
}

class CmdOptimize : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("bathyslam_optimize_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(CmdOptimize, OptimisesTinyGrid) {
  SLAM_REQUIRE_POSEGRAPH_FILE(in, "tinyGrid3D.g2o");
  const fs::path out = dir_ / "tiny_opt.g2o";
  for (const char* objective : {"ml", "chordal"}) {
    const Outcome o =
        run("optimize --g2o " + in + " --out " + out.string() + " --objective " + objective,
            dir_ / "log.txt");
    ASSERT_EQ(o.code, 0) << o.out;
    EXPECT_NE(o.out.find("g2o chi2"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("SE-Sync f"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("converged    yes"), std::string::npos) << o.out;
    const PoseGraph before = read_g2o(in), after = read_g2o(out.string());
    EXPECT_EQ(after.nodes.size(), before.nodes.size());
    EXPECT_LT(g2o_chi2(after), g2o_chi2(before));
  }
}

TEST_F(CmdOptimize, DamagedInputNamesTheLineAndWritesNothing) {
  const fs::path bad = dir_ / "bad.g2o";
  std::ofstream(bad)
      << "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
         "VERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
         "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 0 0 1 0 1\n";
  const fs::path out = dir_ / "out.g2o";
  const Outcome o =
      run("optimize --g2o " + bad.string() + " --out " + out.string(), dir_ / "log.txt");
  EXPECT_EQ(o.code, 2) << o.out;
  EXPECT_NE(o.out.find("bad.g2o:3: information matrix is not positive definite"), std::string::npos)
      << o.out;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().filename().string().find("out.g2o"), std::string::npos)
        << "left behind: " << entry.path();
}

TEST_F(CmdOptimize, ConfigGraphSectionApplies) {
  SLAM_REQUIRE_POSEGRAPH_FILE(in, "smallGrid3D.g2o");
  const fs::path cfg = dir_ / "graph.yaml";
  std::ofstream(cfg) << "graph:\n  loss: none\n  max_iterations: 1\n";
  const fs::path out = dir_ / "small_opt.g2o";
  const Outcome o =
      run("optimize --g2o " + in + " --out " + out.string() + " --config " + cfg.string(),
          dir_ / "log.txt");
  EXPECT_EQ(o.code, 3) << o.out;  // one iteration: not converged, nothing written
  EXPECT_NE(o.out.find("iterations   1\n"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("converged    no"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("not written"), std::string::npos) << o.out;
  EXPECT_FALSE(fs::exists(out));

  std::ofstream(cfg) << "graph:\n  max_iteration: 5\n";
  const fs::path out2 = dir_ / "never.g2o";
  const Outcome bad =
      run("optimize --g2o " + in + " --out " + out2.string() + " --config " + cfg.string(),
          dir_ / "log.txt");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("graph.max_iteration"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(out2));
}

}  // namespace
}  // namespace slam
