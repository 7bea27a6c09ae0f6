// PLY round trips and the reader's handling of other writers' files and of
// malformed ones.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "surfscout/sdk/files.hpp"
#include "surfscout/sdk/ply.hpp"

namespace surfscout {
namespace {

using testing::HasSubstr;

class PlyTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::path(testing::TempDir()) /
        ("ply_test_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& bytes) const {
    const auto path = dir_ / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  /// The message readSurfacePly throws for `bytes`, or "" when it does not throw.
  std::string readError(const std::string& bytes) const {
    const auto path = write("bad.ply", bytes);
    try {
      readSurfacePly(path);
    } catch (const PlyError& e) {
      return e.what();
    }
    return "";
  }

  std::filesystem::path dir_;
};

template <class T>
void append(std::string& bytes, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));  // the test host is little-endian (x86-64)
  bytes.append(raw, sizeof(T));
}

std::vector<SurfacePoint> samplePoints() {
  return {SurfacePoint{Vec3(1.5, -2.25, 3.125), Vec3(0, 0, 1), 0.5},
          SurfacePoint{Vec3(-0.1, 0.2, -0.3), Vec3(0.6, 0.8, 0), 1.0},
          SurfacePoint{Vec3(1e3, 0, 1e-3), Vec3(-1, 0, 0), 0.0}};
}

TEST_F(PlyTest, SurfacePointsRoundTrip) {
  const auto path = dir_ / "surface.ply";
  const std::vector<SurfacePoint> written = samplePoints();
  writeSurfacePly(path, written);
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  const std::vector<SurfacePoint> read = readSurfacePly(path);
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    const SurfacePoint& expected = written[i];
    // Stored as float: equal up to float rounding.
    EXPECT_LT((read[i].p_W - expected.p_W).norm(), 1e-6 * (1 + expected.p_W.norm())) << i;
    EXPECT_LT((read[i].normal_W - expected.normal_W).norm(), 1e-6) << i;
    EXPECT_FLOAT_EQ(read[i].confidence, expected.confidence) << i;
  }
}

TEST_F(PlyTest, WrittenFileIsBinaryLittleEndianWithTheDocumentedProperties) {
  const auto path = dir_ / "surface.ply";
  writeSurfacePly(path, samplePoints());
  std::ifstream in(path, std::ios::binary);
  std::string header, line;
  while (std::getline(in, line) && line != "end_header") header += line + "\n";
  EXPECT_THAT(header, HasSubstr("format binary_little_endian 1.0\n"));
  EXPECT_THAT(header, HasSubstr("element vertex 3\n"));
  EXPECT_THAT(header, HasSubstr("property float x\nproperty float y\nproperty float z\n"
                                "property float nx\nproperty float ny\nproperty float nz\n"
                                "property float confidence\n"));
  const auto data_bytes =
      std::filesystem::file_size(path) - static_cast<std::uintmax_t>(in.tellg());
  EXPECT_EQ(data_bytes, 3u * 7u * sizeof(float));
}

TEST_F(PlyTest, EmptyCloudRoundTrips) {
  const auto path = dir_ / "empty.ply";
  writeSurfacePly(path, {});
  EXPECT_TRUE(readSurfacePly(path).empty());
}

TEST_F(PlyTest, OverwritesAnExistingFile) {
  const auto path = dir_ / "surface.ply";
  writeSurfacePly(path, samplePoints());
  writeSurfacePly(path, {samplePoints().front()});
  EXPECT_EQ(readSurfacePly(path).size(), 1u);
}

TEST_F(PlyTest, AsciiWithPositionsOnlyGivesNanNormalsAndConfidence) {
  const auto path = write("cloud.ply",
                          "ply\r\nformat ascii 1.0\r\ncomment from elsewhere\r\n"
                          "element vertex 2\r\nproperty double x\r\nproperty double y\r\n"
                          "property double z\r\nproperty uchar red\r\nend_header\r\n"
                          "1 2 3 255\r\n-4.5 +5e-1 6e999 0\r\n");
  const std::vector<SurfacePoint> points = readSurfacePly(path);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].p_W, Vec3(1, 2, 3));
  EXPECT_EQ(points[1].p_W.x(), -4.5);
  EXPECT_EQ(points[1].p_W.y(), 0.5);
  EXPECT_TRUE(std::isinf(points[1].p_W.z()));
  EXPECT_TRUE(points[0].normal_W.array().isNaN().all());
  EXPECT_TRUE(std::isnan(points[0].confidence));
}

TEST_F(PlyTest, BinaryWithOtherTypesAndElementsBeforeAndAfterTheVertices) {
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\n"
      "element camera 1\nproperty list uchar float view\n"
      "element vertex 2\nproperty uchar flags\nproperty double x\nproperty float y\n"
      "property int z\nproperty float nx\nproperty float ny\nproperty float nz\n"
      "property double confidence\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  append(bytes, std::uint8_t{2});
  append(bytes, 1.0f);
  append(bytes, 2.0f);
  for (int i = 0; i < 2; ++i) {
    append(bytes, std::uint8_t{7});
    append(bytes, 0.25 * i);
    append(bytes, -1.5f);
    append(bytes, std::int32_t{-3 + i});
    append(bytes, 0.0f);
    append(bytes, 1.0f);
    append(bytes, 0.0f);
    append(bytes, 0.75);
  }
  append(bytes, std::uint8_t{3});
  for (std::int32_t index : {0, 1, 0}) append(bytes, index);
  const std::vector<SurfacePoint> points = readSurfacePly(write("binary.ply", bytes));
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1].p_W, Vec3(0.25, -1.5, -2));
  EXPECT_EQ(points[1].normal_W, Vec3(0, 1, 0));
  EXPECT_EQ(points[1].confidence, 0.75);
}

TEST_F(PlyTest, MeshWithColoursIsWrittenAndItsVerticesRead) {
  TriangleMesh mesh;
  mesh.vertices = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0)};
  mesh.triangles = {Eigen::Vector3i(0, 1, 2)};
  const auto path = dir_ / "mesh.ply";
  writeMeshPly(path, mesh, {Rgb{255, 0, 0}, Rgb{0, 255, 0}, Rgb{0, 0, 255}});
  const std::vector<SurfacePoint> vertices = readSurfacePly(path);
  ASSERT_EQ(vertices.size(), 3u);
  EXPECT_EQ(vertices[1].p_W, Vec3(1, 0, 0));
  // 15 bytes per vertex, 13 per triangle after the header.
  std::ifstream in(path, std::ios::binary);
  std::string line;
  while (std::getline(in, line) && line != "end_header") {
  }
  EXPECT_EQ(std::filesystem::file_size(path) - static_cast<std::uintmax_t>(in.tellg()),
            3u * 15u + 13u);
}

TEST_F(PlyTest, MeshWithTheWrongNumberOfColoursIsRejected) {
  TriangleMesh mesh;
  mesh.vertices = {Eigen::Vector3f(0, 0, 0)};
  try {
    writeMeshPly(dir_ / "mesh.ply", mesh, {});
    FAIL() << "expected PlyError";
  } catch (const PlyError& e) {
    EXPECT_THAT(e.what(), HasSubstr("0 colours for 1 vertices"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "mesh.ply"));
}

TEST_F(PlyTest, UnwritableFolderIsReportedWithThePath) {
  try {
    writeSurfacePly(dir_ / "missing" / "surface.ply", samplePoints());
    FAIL() << "expected FileWriteError";
  } catch (const FileWriteError& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir_ / "missing" / "surface.ply").string()));
  }
}

// A link planted at the temporary name or at the file itself is replaced,
// never written through: its target stays as it was.
TEST_F(PlyTest, PlantedLinksAreNeverWrittenThrough) {
  const auto target = write("target.txt", "keep me\n");
  std::filesystem::create_symlink(target, dir_ / "surface.ply");
  std::filesystem::create_symlink(target, dir_ / "surface.ply.tmp");
  std::filesystem::create_symlink(target, dir_ / ".surface.ply.tmp");
  writeSurfacePly(dir_ / "surface.ply", samplePoints());
  EXPECT_FALSE(std::filesystem::is_symlink(dir_ / "surface.ply"));
  EXPECT_EQ(readSurfacePly(dir_ / "surface.ply").size(), samplePoints().size());
  std::ifstream in(target);
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "keep me");
}

// A header's counts are held against the data before anything is allocated
// for them: a few hundred bytes may claim 2e8 vertices or 1e12 faces.
TEST_F(PlyTest, CountsTheDataCannotHoldAreRefusedBeforeReading) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 200000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  EXPECT_THAT(readError(head + "0 0 0\n"),
              HasSubstr("declares 200000000 vertex rows, which need at least 1200000000 bytes"));
  const auto mesh = write("mesh.ply",
                          "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                          "property float x\nproperty float y\nproperty float z\n"
                          "element face 1000000000000\nproperty list uchar int vertex_indices\n"
                          "end_header\n" +
                              std::string(36, '\0'));
  try {
    checkPlyCounts(mesh);
    FAIL() << "1e12 faces in 36 bytes passed";
  } catch (const PlyError& e) {
    EXPECT_THAT(e.what(), HasSubstr("declares 1000000000000 face rows"));
  }
  EXPECT_NO_THROW(checkPlyCounts(write("ok.ply",
                                       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float "
                                       "x\nproperty float y\nproperty float z\nend_header\n"
                                       "0 0 0\n1 0 0\n0 1 0\n")));
}

TEST_F(PlyTest, ADeviceIsReadOnlyUpToALimit) {
  try {
    readSurfacePly("/dev/zero");
    FAIL() << "no error";
  } catch (const PlyError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/dev/zero: goes on past the limit of 256 MiB"));
  }
}

TEST_F(PlyTest, MalformedFilesAreRejectedNamingFileAndRule) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  EXPECT_THAT(readError("PLY\n"), HasSubstr("bad.ply:1: not a PLY file"));
  EXPECT_THAT(readError("ply\nformat binary_big_endian 1.0\nend_header\n"),
              HasSubstr("bad.ply:2: format 'binary_big_endian' is not supported"));
  EXPECT_THAT(readError("ply\nformat ascii 1.0\nelement vertex 1\n"), HasSubstr("no 'end_header'"));
  EXPECT_THAT(readError("ply\nelement vertex 0\nend_header\n"), HasSubstr("no 'format' line"));
  EXPECT_THAT(readError("ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\nend_header\n"),
              HasSubstr("bad.ply:4: 'property half x': unknown property type 'half'"));
  EXPECT_THAT(readError("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                        "property float y\nend_header\n0 0\n"),
              HasSubstr("needs scalar properties x, y and z"));
  EXPECT_THAT(readError("ply\nformat ascii 1.0\nelement face 0\nend_header\n"),
              HasSubstr("no 'vertex' element"));
  // Long enough for the count check, short of values: 12 bytes, 5 numbers.
  EXPECT_THAT(readError(header + "1 2 3\n4 5   \n"),
              HasSubstr("data ends early, at vertex 1 of 2"));
  EXPECT_THAT(readError(header + "1 2 3\n4 5\n"),
              HasSubstr("declares 2 vertex rows, which need at least 12 bytes"));
  EXPECT_THAT(readError(header + "1 2 3\n4 five 6\n"),
              HasSubstr("'five' is not a number, at vertex 1 of 2"));
  EXPECT_THAT(readError("ply\nformat binary_little_endian 1.0\nelement vertex 1\n"
                        "property float x\nproperty float y\nproperty float z\nend_header\n" +
                        std::string(8, '\0')),
              HasSubstr("the file has 8 after its header (truncated, or a wrong count)"));
  EXPECT_THAT(readError("ply\nformat ascii 1.0\nelement vertex many\nend_header\n"),
              HasSubstr("expected 'element <name> <count>'"));
  EXPECT_THAT(readError(header + "1 2 3\n4 5 6\n7 8 9\n"),
              HasSubstr("data continues after the 2 vertices the header declares"));
  EXPECT_THAT(readError("ply\nformat binary_little_endian 1.0\nelement vertex 1\n"
                        "property float x\nproperty float y\nproperty float z\nend_header\n" +
                        std::string(13, '\0')),
              HasSubstr("data continues after the 1 vertices"));
  // A count no file of this size could hold fails on the data, not on memory.
  EXPECT_THAT(readError("ply\nformat binary_little_endian 1.0\nelement vertex 4000000000000\n"
                        "property float x\nproperty float y\nproperty float z\nend_header\n"),
              HasSubstr("declares 4000000000000 vertex rows"));
  EXPECT_THAT(readError("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty "
                        "float y\nproperty float z\nend_header\v0 0 0"),
              HasSubstr("bad.ply:7: unexpected text after 'end_header'"));
  EXPECT_THAT(readError("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty "
                        "float y\nproperty float z\nend_header"),
              HasSubstr("declares 1 vertex rows"));
  // An ASCII list length is a number of any size (found by fuzzing: it was
  // cast to an integer it did not fit).
  EXPECT_THAT(readError("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int "
                        "vertex_indices\nelement vertex 1\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n1e21 0 1 2\n0 0 0\n"),
              HasSubstr("list length 1e+21 of face 0 is more than the 13 bytes left in the file"));

  try {
    readSurfacePly(dir_ / "absent.ply");
    FAIL() << "expected PlyError";
  } catch (const PlyError& e) {
    EXPECT_THAT(e.what(), HasSubstr("absent.ply: file does not exist"));
  }
}

}  // namespace
}  // namespace surfscout
