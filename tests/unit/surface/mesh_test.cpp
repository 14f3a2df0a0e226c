#include <gtest/gtest.h>
#include <lucent/surface/isosurface.h>
#include <lucent/surface/mesh_processing.h>
#include <lucent/surface/mesh_writers.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.h"
#include "surface_test_util.h"

namespace lucent::surface {
namespace {

Mesh sphereMesh(double radius, Vec3i dims = {48, 48, 48}) {
    VolumeGeometry g;
    g.dims = dims;
    g.spacingMm = {1, 1, 1};
    g.originMm = {-5, 7, 100};
    IsosurfaceOptions o;
    return extractIsosurface(test::sphereVolume(g, radius), o).value();
}

std::vector<char> readAll(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <class T>
T readAt(const std::vector<char>& bytes, std::size_t offset) {
    T v;
    std::memcpy(&v, bytes.data() + offset, sizeof(T));
    return v;
}

TEST(MeshWriters, StlParsesBack) {
    const Mesh mesh = sphereMesh(10);
    test::TempDir dir;
    ASSERT_TRUE(writeMesh(mesh, dir / "s.stl"));
    const auto bytes = readAll(dir / "s.stl");
    ASSERT_GE(bytes.size(), 84u);
    const auto count = readAt<std::uint32_t>(bytes, 80);
    EXPECT_EQ(count, mesh.triangleCount());
    EXPECT_EQ(bytes.size(), 84u + 50u * count);
    // Triangle 0: normal then three vertices.
    const Vec3f& a = mesh.positions[mesh.indices[0]];
    const Vec3f& c = mesh.positions[mesh.indices[2]];
    EXPECT_EQ(readAt<float>(bytes, 84 + 12), a.x);
    EXPECT_EQ(readAt<float>(bytes, 84 + 16), a.y);
    EXPECT_EQ(readAt<float>(bytes, 84 + 20), a.z);
    EXPECT_EQ(readAt<float>(bytes, 84 + 36), c.x);
    const Vec3f n{readAt<float>(bytes, 84), readAt<float>(bytes, 88), readAt<float>(bytes, 92)};
    EXPECT_NEAR(length(n), 1.0f, 1e-4f);
    EXPECT_FALSE(std::filesystem::exists(dir / ("s.stl.tmp-" + std::to_string(::getpid()))));
}

TEST(MeshWriters, PlyParsesBack) {
    const Mesh mesh = sphereMesh(10);
    test::TempDir dir;
    ASSERT_TRUE(writeMesh(mesh, dir / "s.PLY"));
    const auto bytes = readAll(dir / "s.PLY");
    const std::string text(bytes.begin(), bytes.end());
    const std::size_t end = text.find("end_header\n");
    ASSERT_NE(end, std::string::npos);
    std::istringstream header(text.substr(0, end));
    std::string line;
    std::size_t vertices = 0, faces = 0, floatProps = 0;
    bool littleEndian = false;
    while (std::getline(header, line)) {
        std::istringstream words(line);
        std::string w0, w1, w2;
        words >> w0 >> w1 >> w2;
        if (w0 == "format")
            littleEndian = w1 == "binary_little_endian";
        if (w0 == "element" && w1 == "vertex")
            vertices = std::stoul(w2);
        if (w0 == "element" && w1 == "face")
            faces = std::stoul(w2);
        if (w0 == "property" && w1 == "float")
            ++floatProps;
    }
    EXPECT_TRUE(littleEndian);
    EXPECT_EQ(vertices, mesh.vertexCount());
    EXPECT_EQ(faces, mesh.triangleCount());
    EXPECT_EQ(floatProps, 6u);  // x y z nx ny nz
    const std::size_t body = end + std::strlen("end_header\n");
    EXPECT_EQ(bytes.size(), body + vertices * 24 + faces * 13);
    const std::size_t v = 7;
    EXPECT_EQ(readAt<float>(bytes, body + v * 24), mesh.positions[v].x);
    EXPECT_EQ(readAt<float>(bytes, body + v * 24 + 8), mesh.positions[v].z);
    EXPECT_EQ(readAt<float>(bytes, body + v * 24 + 12), mesh.normals[v].x);
    const std::size_t face0 = body + vertices * 24;
    EXPECT_EQ(std::uint8_t(bytes[face0]), 3u);
    EXPECT_EQ(readAt<std::uint32_t>(bytes, face0 + 1), mesh.indices[0]);
    EXPECT_EQ(readAt<std::uint32_t>(bytes, face0 + 9), mesh.indices[2]);
}

TEST(MeshWriters, ObjParsesBack) {
    const Mesh mesh = sphereMesh(10);
    test::TempDir dir;
    ASSERT_TRUE(writeMesh(mesh, dir / "s.obj"));
    std::ifstream in(dir / "s.obj");
    std::string line;
    std::size_t v = 0, vn = 0, f = 0;
    Vec3f first{};
    std::uint32_t firstFace[3] = {};
    while (std::getline(in, line)) {
        std::istringstream words(line);
        std::string tag;
        words >> tag;
        if (tag == "v") {
            if (v == 0)
                words >> first.x >> first.y >> first.z;
            ++v;
        } else if (tag == "vn") {
            ++vn;
        } else if (tag == "f") {
            if (f == 0) {
                for (auto& id : firstFace) {
                    std::string corner;
                    words >> corner;
                    const auto slash = corner.find("//");
                    ASSERT_NE(slash, std::string::npos);
                    EXPECT_EQ(corner.substr(0, slash), corner.substr(slash + 2));
                    id = std::uint32_t(std::stoul(corner.substr(0, slash)));
                }
            }
            ++f;
        }
    }
    EXPECT_EQ(v, mesh.vertexCount());
    EXPECT_EQ(vn, mesh.vertexCount());
    EXPECT_EQ(f, mesh.triangleCount());
    EXPECT_FLOAT_EQ(first.x, mesh.positions[0].x);
    EXPECT_FLOAT_EQ(first.y, mesh.positions[0].y);
    EXPECT_FLOAT_EQ(first.z, mesh.positions[0].z);
    EXPECT_EQ(firstFace[0], mesh.indices[0] + 1);  // OBJ counts from 1
    EXPECT_EQ(firstFace[2], mesh.indices[2] + 1);
}

TEST(MeshWriters, UnknownExtensionAndEmptyMeshWriteNothing) {
    const Mesh mesh = sphereMesh(6, {20, 20, 20});
    test::TempDir dir;
    auto r = writeMesh(mesh, dir / "s.vtk");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
    EXPECT_FALSE(std::filesystem::exists(dir / "s.vtk"));
    r = writeMesh(Mesh{}, dir / "e.stl");
    ASSERT_FALSE(r);
    EXPECT_FALSE(std::filesystem::exists(dir / "e.stl"));
    r = writeMesh(mesh, dir / "missing" / "s.stl");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::Io);
}

TEST(MeshProcessing, LargestComponentKeepsTheBigSphere) {
    VolumeGeometry g;
    g.dims = {60, 40, 40};
    const Vec3d big{20, 20, 20}, small{48, 20, 20};
    const double rBig = 12, rSmall = 6;
    const Volume v = test::fieldVolume(g, [&](const Vec3d& p) {
        return std::max(rBig - length(p - big), rSmall - length(p - small));
    });
    IsosurfaceOptions o;
    Mesh mesh = extractIsosurface(v, o).value();
    const std::size_t before = mesh.triangleCount();
    keepLargestComponent(mesh);
    EXPECT_LT(mesh.triangleCount(), before);
    const MeshMetrics m = measureMesh(mesh);
    EXPECT_TRUE(m.closed);
    EXPECT_NEAR(m.areaMm2, 4 * std::numbers::pi * rBig * rBig,
                0.01 * 4 * std::numbers::pi * rBig * rBig);
    for (const Vec3f& p : mesh.positions) ASSERT_LT(length(Vec3d{p.x, p.y, p.z} - big), rBig + 0.5);
    EXPECT_EQ(mesh.normals.size(), mesh.positions.size());
}

TEST(MeshProcessing, DecimationReachesTheFractionAndKeepsTheShape) {
    Mesh mesh = sphereMesh(18);
    const double area = surfaceArea(mesh);
    const std::size_t before = mesh.triangleCount();
    ASSERT_TRUE(decimate(mesh, 0.25));
    const double ratio = double(mesh.triangleCount()) / double(before);
    EXPECT_GT(ratio, 0.2);
    EXPECT_LE(ratio, 0.26);
    EXPECT_NEAR(surfaceArea(mesh), area, 0.02 * area);
    EXPECT_EQ(mesh.normals.size(), mesh.positions.size());
    for (std::uint32_t id : mesh.indices) ASSERT_LT(id, mesh.vertexCount());
    for (double bad : {0.0, -0.5, 1.5, std::nan("")}) EXPECT_FALSE(decimate(mesh, bad)) << bad;
    const std::size_t now = mesh.triangleCount();
    ASSERT_TRUE(decimate(mesh, 1.0));
    EXPECT_EQ(mesh.triangleCount(), now);
}

TEST(MeshProcessing, TaubinSmoothingReducesNoiseArea) {
    VolumeGeometry g;
    g.dims = {48, 48, 48};
    const Vec3d c{23.5, 23.5, 23.5};
    // A sphere with high-frequency bumps (deterministic hash noise).
    const Volume v = test::fieldVolume(g, [&](const Vec3d& p) {
        const double h = std::sin(p.x * 12.9898 + p.y * 78.233 + p.z * 37.719) * 43758.5453;
        return 16 - length(p - c) + 0.6 * (h - std::floor(h) - 0.5);
    });
    IsosurfaceOptions o;
    Mesh mesh = extractIsosurface(v, o).value();
    const double noisy = surfaceArea(mesh);
    const double volumeBefore = signedVolume(mesh);
    SmoothOptions s;
    s.iterations = 10;
    ASSERT_TRUE(smoothTaubin(mesh, s));
    const double smooth = surfaceArea(mesh);
    EXPECT_LT(smooth, noisy * 0.99);
    EXPECT_GT(smooth, noisy * 0.8);
    // Taubin does not shrink like plain Laplacian smoothing.
    EXPECT_NEAR(signedVolume(mesh), volumeBefore, 0.03 * volumeBefore);
    EXPECT_TRUE(measureMesh(mesh).closed);
    s.mu = 0.1;
    EXPECT_FALSE(smoothTaubin(mesh, s));
}

TEST(MeshMetrics, OpenMeshIsNotClosed) {
    Mesh tri;
    tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    tri.indices = {0, 1, 2};
    const MeshMetrics m = measureMesh(tri);
    EXPECT_FALSE(m.closed);
    EXPECT_EQ(m.boundaryEdges, 3);
    EXPECT_NEAR(m.areaMm2, 0.5, 1e-9);
}

TEST(MeshMetrics, UnitCubeHasVolumeOne) {
    Mesh cube;
    for (int c = 0; c < 8; ++c)
        cube.positions.push_back({float(c & 1), float((c >> 1) & 1), float((c >> 2) & 1)});
    // Two CCW (from outside) triangles per face.
    cube.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                    2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
    const MeshMetrics m = measureMesh(cube);
    EXPECT_TRUE(m.closed);
    EXPECT_TRUE(m.consistentlyOriented);
    EXPECT_NEAR(m.volumeMm3, 1.0, 1e-9);
    EXPECT_NEAR(m.areaMm2, 6.0, 1e-9);
}

}  // namespace
}  // namespace lucent::surface
