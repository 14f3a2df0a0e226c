// `lucent centerline`: a path through a lumen, written as the --curve JSON.
#include <gtest/gtest.h>
#include <lucent/io/nifti.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace lucent {
namespace {

using cli_test::quote;
using cli_test::runLucent;

// Tissue at 40 HU with a straight air tube (radius 4 mm) along y at x = 3, z = -2.
void writeTube(const std::filesystem::path& path) {
    VolumeGeometry g;
    g.dims = {24, 40, 24};
    g.originMm = {-12, -20, -12};
    Volume v = Volume::create(g, VoxelType::Int16).value();
    const Affine3 w = g.worldFromIndex();
    for (std::int64_t k = 0; k < g.dims.z; ++k)
        for (std::int64_t j = 0; j < g.dims.y; ++j)
            for (std::int64_t i = 0; i < g.dims.x; ++i) {
                const Vec3d p = w.apply({double(i), double(j), double(k)});
                v.setValue(i, j, k, std::hypot(p.x - 3, p.z + 2) < 4 ? -1000 : 40);
            }
    ASSERT_TRUE(io::writeNifti(v, path));
}

TEST(CenterlineCli, WritesAPathAlongTheTubesAxis) {
    test::TempDir dir;
    writeTube(dir / "tube.nii");
    // Both ends 2 mm off the axis: the path moves to the middle.
    const auto r = runLucent("centerline " + quote(dir / "tube.nii") +
                             " --from 4,-15,-1 --to 2,15,-3 -o " + quote(dir / "path.json"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("wrote"), std::string::npos);
    const auto j = nlohmann::json::parse(cli_test::slurp(dir / "path.json"));
    const auto& points = j["points"];
    ASSERT_GT(points.size(), 20u);
    for (std::size_t i = 3; i + 3 < points.size(); ++i) {
        EXPECT_LT(std::hypot(points[i][0].get<double>() - 3, points[i][2].get<double>() + 2), 1.0)
            << "point " << i;
    }
    // The path is a --curve for slice (a straightened reformation along the lumen).
    const auto cpr = runLucent("slice " + quote(dir / "tube.nii") + " --curve " +
                               quote(dir / "path.json") + " --width 20 -o " + quote(dir / "c.png"));
    EXPECT_EQ(cpr.exitCode, 0) << cpr.err;
}

TEST(CenterlineCli, PointsOutsideTheLumenAreOneLineErrors) {
    test::TempDir dir;
    writeTube(dir / "tube.nii");
    const std::string base =
        "centerline " + quote(dir / "tube.nii") + " -o " + quote(dir / "p.json");
    for (const char* points : {" --from -10,0,-10 --to 3,15,-2", " --from 3,-15,-2 --to 300,0,0",
                               " --from 3,-15 --to 3,15,-2"}) {
        const auto r = runLucent(base + points);
        EXPECT_NE(r.exitCode, 0) << points;
        EXPECT_EQ(cli_test::lineCount(r.err), 1) << r.err;
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "p.json"));
    EXPECT_EQ(runLucent(base + " --from 3,-15,-2 --to 3,15,-2 -o x.txt").exitCode, 1);
}

}  // namespace
}  // namespace lucent
