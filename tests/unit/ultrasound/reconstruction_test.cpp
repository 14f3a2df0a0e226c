// Reconstruction against known answers: a known volume sliced at known poses comes back,
// frames with a bad transform status are skipped, the fan mask keeps exactly the fan, and
// the compounding modes give the mean, maximum and latest value.
#include <gtest/gtest.h>
#include <lucent/ultrasound/frame_placement.h>
#include <lucent/ultrasound/reconstruction.h>
#include <lucent/ultrasound/tracked_sequence.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "support/test_support.h"
#include "unit/ultrasound/sequence_fixture.h"

namespace lucent::ultrasound {
namespace {

using test::SyntheticFrame;

// The anatomy the frames are cut from, in reference mm.
double field(const Vec3d& p) {
    return 128 + 100 * std::sin(p.x / 6) * std::cos(p.y / 7) * std::cos(p.z / 5);
}

const FrameTransform kImageToProbe{"Image", "Probe",
                                   Affine3{Mat3::diagonal({0.5, 0.5, 0.5}), {0, 0, 0}}};

Affine3 rotationAboutX(double deg, const Vec3d& translation) {
    const double a = deg * std::numbers::pi / 180, c = std::cos(a), s = std::sin(a);
    Affine3 m;
    m.linear = Mat3::fromColumns({1, 0, 0}, {0, c, s}, {0, -s, c});
    m.translation = translation;
    return m;
}

// A sweep along z with a slight wobble, each pixel the field at its reference position.
std::vector<SyntheticFrame> sweep(int width, int height, int count) {
    std::vector<SyntheticFrame> frames;
    for (int f = 0; f < count; ++f) {
        SyntheticFrame frame;
        frame.probeToTracker = rotationAboutX(90 + 3 * std::sin(f / 5.0), {0, 0, 0.35 * f});
        const Affine3 imageToReference = frame.probeToTracker * kImageToProbe.matrix;
        for (int j = 0; j < height; ++j) {
            for (int i = 0; i < width; ++i)
                frame.pixels.push_back(std::uint8_t(
                    std::lround(field(imageToReference.apply({double(i), double(j), 0})))));
        }
        frames.push_back(std::move(frame));
    }
    return frames;
}

SyntheticFrame uniformFrame(int width, int height, std::uint8_t value) {
    return {std::vector<std::uint8_t>(std::size_t(width * height), value), Affine3{}};
}

struct Loaded {
    TrackedSequence sequence;
    Placement placement;
};

Loaded load(const std::filesystem::path& path, const FrameTransform& calibration = kImageToProbe) {
    auto seq = readTrackedSequence(path);
    EXPECT_TRUE(seq) << seq.error().message;
    auto placed = placeFrames(*seq, {calibration}, "Image", "Reference");
    EXPECT_TRUE(placed) << placed.error().message;
    return {std::move(*seq), std::move(*placed)};
}

TEST(Reconstruction, ASlicedVolumeComesBack) {
    lucent::test::TempDir dir;
    test::writeSequence(dir / "sweep.igs.mha", 64, 48, sweep(64, 48, 60));
    const Loaded in = load(dir / "sweep.igs.mha");
    ReconstructionSettings s;
    s.spacingMm = {0.5, 0.5, 0.5};
    s.interpolation = Interpolation::Linear;
    auto rec = reconstructVolume(*in.sequence.images, in.placement.frames, s);
    ASSERT_TRUE(rec) << rec.error().message;
    // Normalised cross-correlation with the field over the voxels the frames reached.
    const Volume& v = rec->volume;
    const Affine3 world = v.worldFromIndex();
    double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    for (std::int64_t k = 0; k < v.dims().z; ++k) {
        for (std::int64_t j = 0; j < v.dims().y; ++j) {
            for (std::int64_t i = 0; i < v.dims().x; ++i) {
                const double x = v.value(i, j, k);
                if (x == 0)
                    continue;
                const double y = field(world.apply({double(i), double(j), double(k)}));
                n += 1, sa += x, sb += y, saa += x * x, sbb += y * y, sab += x * y;
            }
        }
    }
    ASSERT_GT(n, 0.5 * double(v.voxelCount()));
    const double ncc = (sab / n - sa / n * sb / n) /
                       std::sqrt((saa / n - sa / n * sa / n) * (sbb / n - sb / n * sb / n));
    EXPECT_GE(ncc, 0.98);
}

TEST(Reconstruction, AnyThreadCountGivesTheSameVolume) {
    lucent::test::TempDir dir;
    test::writeSequence(dir / "sweep.igs.mha", 64, 48, sweep(64, 48, 30));
    const Loaded in = load(dir / "sweep.igs.mha");
    ReconstructionSettings s;
    s.spacingMm = {0.4, 0.4, 0.4};
    s.interpolation = Interpolation::Linear;
    s.compounding = Compounding::Latest;
    s.fillHoles = true;
    s.holeFilling = {{HoleFillingElement::Type::Stick}, {HoleFillingElement::Type::Gaussian}};
    auto one = reconstructVolume(*in.sequence.images, in.placement.frames, s,
                                 {.threads = 1, .progress = {}});
    auto two = reconstructVolume(*in.sequence.images, in.placement.frames, s,
                                 {.threads = 2, .progress = {}});
    ASSERT_TRUE(one && two);
    EXPECT_TRUE(std::ranges::equal(one->volume.bytes(), two->volume.bytes()));
}

TEST(Reconstruction, FramesWithABadTransformStatusAreSkipped) {
    lucent::test::TempDir dir;
    auto frames = sweep(16, 12, 6);
    frames[3].probeStatus = "INVALID";
    test::writeSequence(dir / "s.igs.mha", 16, 12, frames);
    const Loaded in = load(dir / "s.igs.mha");
    ASSERT_EQ(in.placement.frames.size(), 5u);
    for (const PlacedFrame& f : in.placement.frames) EXPECT_NE(f.index, 3);
    ASSERT_EQ(in.placement.notes.size(), 1u);
    EXPECT_NE(in.placement.notes[0].find("frame 3"), std::string::npos);
    EXPECT_NE(in.placement.notes[0].find("ProbeToTracker"), std::string::npos);
}

TEST(Reconstruction, TheFanMaskKeepsExactlyTheFan) {
    lucent::test::TempDir dir;
    test::writeSequence(dir / "f.igs.mha", 41, 41, {uniformFrame(41, 41, 200)});
    const Loaded in = load(dir / "f.igs.mha", {"Image", "Probe", Affine3{}});
    ReconstructionSettings s;
    s.fan = FanMask{{-30, 30}, {20.3, -0.6}, 5, 30};
    auto rec = reconstructVolume(*in.sequence.images, in.placement.frames, s);
    ASSERT_TRUE(rec) << rec.error().message;
    ASSERT_EQ(rec->volume.dims().z, 1);
    int mismatches = 0, inFan = 0;
    for (int j = 0; j < 41; ++j) {
        for (int i = 0; i < 41; ++i) {
            const double dx = i - 20.3, dy = j + 0.6, r = std::hypot(dx, dy);
            const bool fan =
                dy > 0 && std::abs(dx) <= std::tan(std::numbers::pi / 6) * dy && r >= 5 && r <= 30;
            inFan += fan;
            mismatches += fan != (rec->volume.value(i, j, 0) == 200);
        }
    }
    EXPECT_GT(inFan, 100);
    EXPECT_EQ(mismatches, 0);
}

TEST(Reconstruction, CompoundingGivesMeanMaximumAndLatest) {
    lucent::test::TempDir dir;
    test::writeSequence(dir / "c.igs.mha", 8, 8,
                        {uniformFrame(8, 8, 100), uniformFrame(8, 8, 201)});
    const Loaded in = load(dir / "c.igs.mha", {"Image", "Probe", Affine3{}});
    const auto valueWith = [&](Compounding c, Interpolation interpolation) {
        ReconstructionSettings s;
        s.compounding = c;
        s.interpolation = interpolation;
        auto rec = reconstructVolume(*in.sequence.images, in.placement.frames, s);
        EXPECT_TRUE(rec);
        return rec->volume.value(3, 3, 0);
    };
    EXPECT_EQ(valueWith(Compounding::Mean, Interpolation::NearestNeighbor),
              151);  // 150.5 rounds up
    EXPECT_EQ(valueWith(Compounding::Maximum, Interpolation::NearestNeighbor), 201);
    EXPECT_EQ(valueWith(Compounding::Latest, Interpolation::NearestNeighbor), 201);
    auto reversed = in.placement.frames;
    std::swap(reversed[0], reversed[1]);
    ReconstructionSettings latest;
    latest.compounding = Compounding::Latest;
    auto rec = reconstructVolume(*in.sequence.images, reversed, latest);
    ASSERT_TRUE(rec);
    EXPECT_EQ(rec->volume.value(3, 3, 0), 100);
}

TEST(Reconstruction, RefusesAGridOverTheMemoryLimitBeforeAllocating) {
    lucent::test::TempDir dir;
    test::writeSequence(dir / "s.igs.mha", 16, 12, sweep(16, 12, 4));
    const Loaded in = load(dir / "s.igs.mha");
    ReconstructionSettings s;
    s.spacingMm = {0.01, 0.01, 0.01};
    auto rec = reconstructVolume(*in.sequence.images, in.placement.frames, s,
                                 {.maxBytes = 1 << 20, .threads = 0, .progress = {}});
    ASSERT_FALSE(rec);
    EXPECT_EQ(rec.error().code, ErrorCode::TooLarge);
}

TEST(Reconstruction, AMissingTransformOrSingularCalibrationIsRefused) {
    lucent::test::TempDir dir;
    test::writeSequence(dir / "s.igs.mha", 16, 12, sweep(16, 12, 3));
    auto seq = readTrackedSequence(dir / "s.igs.mha");
    ASSERT_TRUE(seq);
    auto noPath = placeFrames(*seq, {kImageToProbe}, "Image", "Patient");
    ASSERT_FALSE(noPath);
    EXPECT_NE(noPath.error().message.find("Patient"), std::string::npos);
    const FrameTransform singular{"Image", "Probe", Affine3{Mat3::diagonal({1, 0, 1}), {}}};
    EXPECT_FALSE(placeFrames(*seq, {singular}, "Image", "Reference"));
}

TEST(TrackedSequence, ReadsFramesTransformsAndOrientation) {
    lucent::test::TempDir dir;
    SyntheticFrame frame = uniformFrame(4, 2, 0);
    frame.pixels = {1, 2, 3, 4, 5, 6, 7, 8};
    test::writeSequence(dir / "u.igs.mha", 4, 2, {frame}, "UN");
    auto seq = readTrackedSequence(dir / "u.igs.mha");
    ASSERT_TRUE(seq) << seq.error().message;
    EXPECT_EQ(seq->storedOrientation, "UN");
    // UN: both axes flipped into MF.
    EXPECT_EQ(seq->images->value(0, 0, 0), 8);
    EXPECT_EQ(seq->images->value(3, 1, 0), 1);
    EXPECT_EQ(seq->transformNames(),
              (std::vector<std::string>{"ProbeToTracker", "ReferenceToTracker"}));
    EXPECT_TRUE(isTrackedSequence(dir / "u.igs.mha"));
}

TEST(TrackedSequence, SplitsTransformNames) {
    EXPECT_EQ(splitTransformName("ProbeToTracker"),
              (std::pair<std::string, std::string>{"Probe", "Tracker"}));
    EXPECT_EQ(splitTransformName("TopToBottom"),
              (std::pair<std::string, std::string>{"Top", "Bottom"}));
    EXPECT_FALSE(splitTransformName("Probe"));
    EXPECT_FALSE(splitTransformName("ToTracker"));
}

}  // namespace
}  // namespace lucent::ultrasound

namespace lucent::ultrasound {
namespace {

// The same two frames as .igs.nrrd (key:=value fields) and as .igs.mhd with a .raw beside it.
TEST(TrackedSequence, ReadsNrrdAndDetachedMetaImageSequences) {
    lucent::test::TempDir dir;
    const std::string fields =
        "Seq_Frame0000_ProbeToTrackerTransform{S}1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n"
        "Seq_Frame0000_ProbeToTrackerTransformStatus{S}OK\n"
        "Seq_Frame0001_ProbeToTrackerTransform{S}1 0 0 0 0 1 0 0 0 0 1 2 0 0 0 1\n"
        "Seq_Frame0001_ProbeToTrackerTransformStatus{S}INVALID\n";
    const auto withSeparator = [&](const std::string& sep) {
        std::string s = fields;
        for (std::size_t at; (at = s.find("{S}")) != std::string::npos;) s.replace(at, 3, sep);
        return s;
    };
    const std::string pixels(8, '\x07');
    {
        std::ofstream nrrd(dir / "s.igs.nrrd", std::ios::binary);
        nrrd << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nkinds: domain domain list\n"
             << "encoding: raw\nendian: little\n"
             << withSeparator(":=") << "\n"
             << pixels;
    }
    {
        std::ofstream mhd(dir / "s.igs.mhd", std::ios::binary);
        mhd << "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n"
            << withSeparator(" = ") << "ElementDataFile = s.raw\n";
        std::ofstream(dir / "s.raw", std::ios::binary) << pixels;
    }
    for (const char* name : {"s.igs.nrrd", "s.igs.mhd"}) {
        auto seq = readTrackedSequence(dir / name);
        ASSERT_TRUE(seq) << name << ": " << seq.error().message;
        ASSERT_EQ(seq->frames.size(), 2u) << name;
        EXPECT_EQ(seq->frames[0].transforms.size(), 1u) << name;
        EXPECT_EQ(seq->frames[1].invalidTransforms, std::vector<std::string>{"ProbeToTracker"});
        EXPECT_EQ(seq->images->value(1, 1, 1), 7) << name;
    }
}

TEST(TrackedSequence, RefusesAMalformedMatrixNamingTheLine) {
    lucent::test::TempDir dir;
    std::ofstream(dir / "m.igs.mha", std::ios::binary)
        << "ObjectType = Image\nNDims = 3\nDimSize = 1 1 1\nElementType = MET_UCHAR\n"
        << "Seq_Frame0000_ProbeToTrackerTransform = 1 0 0\n"
        << "ElementDataFile = LOCAL\n"
        << '\x01';
    auto seq = readTrackedSequence(dir / "m.igs.mha");
    ASSERT_FALSE(seq);
    EXPECT_EQ(seq.error().code, ErrorCode::InvalidFormat);
    EXPECT_NE(seq.error().message.find("header line 5"), std::string::npos) << seq.error().message;
}

}  // namespace
}  // namespace lucent::ultrasound
