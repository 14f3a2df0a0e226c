// The head phantom written through every writer (NIfTI, NRRD, MetaImage, DICOM series) and read
// back through io::open keeps its left/anterior/superior markers at the same LPS positions.
// A left/right flip anywhere in a reader or writer fails here.
#include <gtest/gtest.h>
#include <lucent/io/dicom.h>
#include <lucent/io/open.h>
#include <lucent/volume/phantom.h>
#include <support/test_support.h>

namespace lucent {

namespace {

HeadPhantomOptions phantomOptions() {
    HeadPhantomOptions o;
    o.dims = {48, 56, 40};
    o.spacingMm = {3.0, 3.5, 4.0};  // anisotropic, so swapped axes would show
    return o;
}

void expectMarkersAt(const Volume& v, const PhantomMarkers& expected, const std::string& label) {
    struct Case {
        double value;
        Vec3d where;
        const char* name;
    };
    for (const Case& c : {Case{kPhantomLeftMarkerHu, expected.leftMm, "left"},
                          Case{kPhantomAnteriorMarkerHu, expected.anteriorMm, "anterior"},
                          Case{kPhantomSuperiorMarkerHu, expected.superiorMm, "superior"}}) {
        auto found = centroidOfValue(v, c.value);
        ASSERT_TRUE(found) << label << ": " << c.name << " marker missing";
        EXPECT_NEAR(found->x, c.where.x, 1e-3) << label << " " << c.name;
        EXPECT_NEAR(found->y, c.where.y, 1e-3) << label << " " << c.name;
        EXPECT_NEAR(found->z, c.where.z, 1e-3) << label << " " << c.name;
    }
}

class OrientationRoundTrip : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(OrientationRoundTrip, MarkersKeepTheirWorldPositions) {
    const auto options = phantomOptions();
    auto phantom = makeHeadPhantom(options);
    ASSERT_TRUE(phantom);
    // The oracle is where the markers are in the phantom itself (checked against construction
    // in phantom_test), so this compares world positions across the write/read pair.
    auto left = centroidOfValue(*phantom, kPhantomLeftMarkerHu);
    auto anterior = centroidOfValue(*phantom, kPhantomAnteriorMarkerHu);
    auto superior = centroidOfValue(*phantom, kPhantomSuperiorMarkerHu);
    ASSERT_TRUE(left && anterior && superior);
    const PhantomMarkers expected{*left, *anterior, *superior};

    test::TempDir dir;
    const std::string ext = GetParam();
    std::filesystem::path out = dir / ("phantom" + ext);
    Result<void> written =
        ext == "dicom" ? io::writeDicomSeries(*phantom, out) : io::writeVolume(*phantom, out);
    ASSERT_TRUE(written) << written.error().describe();
    auto back = io::open(out);
    ASSERT_TRUE(back) << back.error().describe();
    EXPECT_EQ(back->dims(), phantom->dims());
    EXPECT_EQ(back->geometry().orientationCode(), "LPS");
    expectMarkersAt(*back, expected, ext);
}

INSTANTIATE_TEST_SUITE_P(EveryWriter,
                         OrientationRoundTrip,
                         ::testing::Values(".nii", ".nii.gz", ".nrrd", ".mha", ".mhd", "dicom"),
                         [](const auto& testInfo) {
                             std::string name = testInfo.param;
                             for (char& ch : name) {
                                 if (ch == '.')
                                     ch = '_';
                             }
                             return name == "dicom" ? name : "ext" + name;
                         });

}  // namespace lucent
