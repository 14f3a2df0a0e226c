#include <gtest/gtest.h>
#include <lucent/mpr/plane.h>
#include <lucent/segment/slice_overlay.h>
#include <lucent/volume/phantom.h>
#include <support/label_fixtures.h>

namespace lucent::segment {
namespace {

// The centroid (world mm) of the pixels `select` accepts.
template <class Select>
Vec3d pixelCentroid(const mpr::SliceImage& image, Select select) {
    Vec3d sum{0, 0, 0};
    int n = 0;
    const auto& g = image.geometry;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            if (!select(x, y))
                continue;
            sum += g.originMm + g.u * (x * g.pixelSpacingMm) + g.v * (y * g.pixelSpacingMm);
            ++n;
        }
    EXPECT_GT(n, 0);
    return n ? sum / double(n) : sum;
}

// A ball drawn around the phantom's left marker, in a grid rotated and scaled against the
// phantom's, lands on the marker in an axial slice through it.
TEST(SliceOverlay, LabelInAnotherGridLandsOnTheAnatomysMarker) {
    const Volume phantom = makeHeadPhantom().value();
    const Vec3d marker = headPhantomMarkers().leftMm;
    const auto grid = test::rotatedGrid(marker, 8, {0.7, 1.1, 0.9}, 50);
    const auto labels = LabelMap::fromVolume(test::ballLabels(grid, marker, 4, 1)).value();

    const auto plane =
        mpr::planeAtPosition(mpr::Orientation::Axial, phantom.geometry(), marker.z).value();
    mpr::ResliceOptions options;
    options.interpolation = mpr::SliceInterpolation::Nearest;
    const auto image = mpr::reslice(phantom, plane, options).value();
    const auto onSlice = sliceLabels(labels, image.geometry, image.width, image.height);

    const Vec3d labelled = pixelCentroid(image, [&](int x, int y) {
        return onSlice[std::size_t(y) * std::size_t(image.width) + std::size_t(x)] == 1;
    });
    const Vec3d bright =
        pixelCentroid(image, [&](int x, int y) { return image.at(x, y) == kPhantomLeftMarkerHu; });
    EXPECT_LT(length(labelled - marker), 0.7);
    EXPECT_LT(length(labelled - bright), 0.7);
}

TEST(SliceOverlay, FillsAtTheOpacityAndOutlinesInFullColour) {
    // A 3x3 block of label 2 in a 5x5 image.
    const int w = 5, h = 5;
    std::vector<std::uint8_t> gray(25, 100);
    std::vector<std::uint16_t> labels(25, 0);
    for (int y = 1; y <= 3; ++y)
        for (int x = 1; x <= 3; ++x) labels[std::size_t(y * w + x)] = 2;
    ColorTable table;
    table.set(2, {"block", {1, 0, 0}, 1, true});

    SliceOverlayOptions fill;
    fill.opacity = 0.5f;
    auto filled = grayToRgb(gray);
    drawLabels(filled, w, h, labels, table, fill);
    const std::size_t centre = 3 * std::size_t(2 * w + 2);
    EXPECT_EQ(filled[centre], 178);  // 100 * 0.5 + 255 * 0.5, rounded
    EXPECT_EQ(filled[centre + 1], 50);
    EXPECT_EQ(filled[0], 100);  // unlabelled: grey

    SliceOverlayOptions outline;
    outline.opacity = 0;
    outline.outline = true;
    auto outlined = grayToRgb(gray);
    drawLabels(outlined, w, h, labels, table, outline);
    const std::size_t edge = 3 * std::size_t(1 * w + 2);
    EXPECT_EQ(outlined[edge], 255);
    EXPECT_EQ(outlined[edge + 1], 0);
    EXPECT_EQ(outlined[centre], 100);  // inside, not on the boundary: untouched at opacity 0

    SliceOverlayOptions hidden = fill;
    hidden.shown = {7};
    auto untouched = grayToRgb(gray);
    drawLabels(untouched, w, h, labels, table, hidden);
    EXPECT_EQ(untouched[centre], 100);
}

}  // namespace
}  // namespace lucent::segment
