// Synthetic tracked-frame sequences for the ultrasound tests: frames written as a PLUS
// sequence metafile (uncompressed .igs.mha) with per-frame ProbeToTracker and
// ReferenceToTracker transforms, so the reader, the transform chain and the reconstruction
// are tested together against a known answer.
#pragma once

#include <lucent/core/math.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace lucent::ultrasound::test {

struct SyntheticFrame {
    std::vector<std::uint8_t> pixels;  // width x height, rows top to bottom
    Affine3 probeToTracker;
    std::string probeStatus = "OK";
};

inline std::string matrixText(const Affine3& a) {
    std::string s;
    char buf[64];
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            std::snprintf(buf, sizeof buf, "%.17g ", a.linear.m[r][c]);
            s += buf;
        }
        std::snprintf(buf, sizeof buf, "%.17g ", a.translation[r]);
        s += buf;
    }
    return s + "0 0 0 1";
}

// ReferenceToTracker is the identity in every frame, so ImageToReference =
// ProbeToTracker * ImageToProbe.
inline void writeSequence(const std::filesystem::path& path,
                          int width,
                          int height,
                          const std::vector<SyntheticFrame>& frames,
                          const std::string& orientation = "MF") {
    std::ofstream out(path, std::ios::binary);
    out << "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
        << "CompressedData = False\nDimSize = " << width << " " << height << " " << frames.size()
        << "\nElementSpacing = 1 1 1\nElementType = MET_UCHAR\nOffset = 0 0 0\n"
        << "TransformMatrix = 1 0 0 0 1 0 0 0 1\nUltrasoundImageOrientation = " << orientation
        << "\n";
    char name[32];
    for (std::size_t f = 0; f < frames.size(); ++f) {
        std::snprintf(name, sizeof name, "Seq_Frame%04zu_", f);
        out << name << "ProbeToTrackerTransform = " << matrixText(frames[f].probeToTracker) << "\n"
            << name << "ProbeToTrackerTransformStatus = " << frames[f].probeStatus << "\n"
            << name << "ReferenceToTrackerTransform = " << matrixText(Affine3{}) << "\n"
            << name << "ReferenceToTrackerTransformStatus = OK\n"
            << name << "Timestamp = " << 0.1 * double(f) << "\n"
            << name << "ImageStatus = OK\n";
    }
    out << "ElementDataFile = LOCAL\n";
    for (const SyntheticFrame& f : frames)
        out.write(reinterpret_cast<const char*>(f.pixels.data()), std::streamsize(f.pixels.size()));
}

}  // namespace lucent::ultrasound::test
