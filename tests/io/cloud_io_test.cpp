// Point-cloud readers (PLY ascii/binary, PCD ascii/binary, CSV) and `bathyslam register`.
#include "io/cloud_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/error.hpp"
#include "core/pose.hpp"
#include "registration/synthetic_seabed.hpp"

namespace slam {
namespace {

namespace fs = std::filesystem;

class CloudIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("bathyslam_cloud_io_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& content) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  fs::path dir_;
};

std::string expect_error(const fs::path& p) {
  try {
    read_point_cloud(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST_F(CloudIo, ReadsAsciiPlyPcdAndCsv) {
  const auto ply = write("a.ply",
                         "ply\nformat ascii 1.0\ncomment x\nelement vertex 2\nproperty float y\n"
                         "property float x\nproperty double z\nelement face 0\n"
                         "property list uchar int vertex_indices\nend_header\n1 2 3\n4 5 6\n");
  PointCloud c = read_point_cloud(ply);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3d(5, 4, 6));
  const auto pcd = write("a.pcd",
                         "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\n"
                         "TYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n"
                         "1 2 3 9\nnan nan nan 0\n7 8 9 1\n");
  c = read_point_cloud(pcd);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3d(7, 8, 9));
  const auto csv = write("a.csv", "id,z,x,y\n0,-10.5,1,2\n1,-11,3,4\n");
  c = read_point_cloud(csv);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[0], Eigen::Vector3d(1, 2, -10.5));
}

TEST_F(CloudIo, ReadsBinaryPlyAndPcd) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\n"
      "property double y\nproperty double z\nproperty uchar red\nend_header\n";
  const double v[6] = {1.5, -2.5, 3.25, 4, 5, 6};
  for (int i = 0; i < 2; ++i) {
    ply.append(reinterpret_cast<const char*>(&v[3 * i]), 24);
    ply.push_back('\x07');
  }
  PointCloud c = read_point_cloud(write("b.ply", ply));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[0], Eigen::Vector3d(1.5, -2.5, 3.25));
  EXPECT_EQ(c.points[1], Eigen::Vector3d(4, 5, 6));
  std::string pcd =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
      "POINTS 1\nDATA binary\n";
  const float f[3] = {0.5f, 1.5f, -2.0f};
  pcd.append(reinterpret_cast<const char*>(f), 12);
  c = read_point_cloud(write("b.pcd", pcd));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.points[0], Eigen::Vector3d(0.5, 1.5, -2.0));
}

TEST_F(CloudIo, CsvCarriesOptionalPointCovariances) {
  const auto csv = write("cov.csv",
                         "x,y,z,cxx,cxy,cxz,cyy,cyz,czz\n1,2,3,0.04,0.01,0,0.09,0,0.0004\n"
                         "4,5,6,1,0,0,1,0,1\n");
  const PointCloud c = read_point_cloud(csv);
  ASSERT_TRUE(c.has_sensor_covariances());
  EXPECT_DOUBLE_EQ(c.sensor_covariances[0](0, 1), 0.01);
  EXPECT_DOUBLE_EQ(c.sensor_covariances[0](1, 0), 0.01);
  EXPECT_DOUBLE_EQ(c.sensor_covariances[0](2, 2), 0.0004);
  EXPECT_FALSE(read_point_cloud(write("plain.csv", "x,y,z\n1,2,3\n")).has_sensor_covariances());
  const auto partial = write("p.csv", "x,y,z,cxx,cyy,czz\n1,2,3,1,1,1\n");
  EXPECT_EQ(
      expect_error(partial),
      partial.string() + ":1: covariance columns need all six of cxx, cxy, cxz, cyy, cyz, czz");
  const auto notpd =
      write("n.csv", "x,y,z,cxx,cxy,cxz,cyy,cyz,czz\n1,2,3,1,0,0,1,0,1\n1,2,3,1,2,0,1,0,1\n");
  EXPECT_EQ(expect_error(notpd), notpd.string() + ":3: covariance is not positive definite");
  const auto bad = write("b.csv", "x,y,z,cxx,cxy,cxz,cyy,cyz,czz\n1,2,3,1,0,0,x,0,1\n");
  EXPECT_EQ(expect_error(bad), bad.string() + ":2: bad cyy in '1,2,3,1,0,0,x,0,1'");
}

TEST_F(CloudIo, BadInputNamesFileAndPlace) {
  const auto csv = write("bad.csv", "x,y,z\n1,2,3\n4,five,6\n");
  EXPECT_EQ(expect_error(csv), csv.string() + ":3: bad number in '4,five,6'");
  const auto ply = write("short.ply",
                         "ply\nformat binary_little_endian 1.0\nelement vertex 5\n"
                         "property float x\nproperty float y\nproperty float z\nend_header\nabc");
  EXPECT_NE(expect_error(ply).find(ply.string() + ": byte "), std::string::npos);
  EXPECT_NE(expect_error(ply).find("file ends inside the vertex data"), std::string::npos);
  const auto noxyz = write("n.csv", "a,b,c\n1,2,3\n");
  EXPECT_EQ(expect_error(noxyz), noxyz.string() + ":1: header has no x, y, z columns");
  EXPECT_EQ(expect_error(dir_ / "missing.ply"), (dir_ / "missing.ply").string() + ": cannot open");
  const auto ext = write("a.las", "");
  EXPECT_NE(expect_error(ext).find("unknown point-cloud extension"), std::string::npos);
}

TEST_F(CloudIo, RegisterCommandRecoversTransformBetweenFiles) {
  std::mt19937 rng(3);
  test::Seabed bed;
  const Eigen::Isometry3d T_true = make_pose(61.0, 19.5, -19.8, 0, 0, deg2rad(31.0));
  const PointCloud target = test::sample_seabed(bed, 0, 60, 0, 40, 0.5, 0.05, rng);
  const PointCloud source = test::sample_seabed(bed, 25, 95, 0, 40, 0.5, 0.05, rng, T_true);
  write_point_cloud_csv(dir_ / "t.csv", target);
  write_point_cloud_csv(dir_ / "s.csv", source);
  const fs::path out = dir_ / "out.txt";
  const std::string cmd =
      std::string(BATHYSLAM_BIN) + " register --target " + (dir_ / "t.csv").string() +
      " --source " + (dir_ / "s.csv").string() +
      " --init 60,20,-20,0,0,30 --set registration.max_correspondence_distance=3 > " +
      out.string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("converged         yes"), std::string::npos) << text;
  double x, y, z, roll, pitch, yaw;
  const auto pos = text.find("T_target_source   ");
  ASSERT_NE(pos, std::string::npos);
  ASSERT_EQ(std::sscanf(text.c_str() + pos,
                        "T_target_source   x %lf y %lf z %lf m, roll %lf pitch %lf yaw %lf", &x, &y,
                        &z, &roll, &pitch, &yaw),
            6)
      << text;
  EXPECT_NEAR(x, 61.0, 0.1);
  EXPECT_NEAR(y, 19.5, 0.1);
  EXPECT_NEAR(z, -19.8, 0.05);
  EXPECT_NEAR(yaw, 31.0, 0.25);  // yaw sigma here is ~0.07 deg (few pockmarks overlap)
  // Bad input: exit code 2 and the file:line in the message.
  write("bad.csv", "x,y,z\n1,2\n");
  const std::string bad = std::string(BATHYSLAM_BIN) + " register --target " +
                          (dir_ / "bad.csv").string() + " --source " + (dir_ / "s.csv").string() +
                          " > " + out.string() + " 2>&1";
  const int rc = std::system(bad.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  std::ifstream in2(out);
  std::string err((std::istreambuf_iterator<char>(in2)), {});
  EXPECT_NE(err.find((dir_ / "bad.csv").string() + ":2: expected at least 3 columns"),
            std::string::npos)
      << err;
}

}  // namespace
}  // namespace slam
