// Hand-built DICOM slices for tests: Explicit VR Little Endian, element by element, so a test
// controls every header field (PhotometricInterpretation, rescale, positions, a missing
// PixelData, the transfer syntax UID) without going through Lucent's own writer.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace lucent::test {

struct DicomSliceSpec {
    int rows = 4;
    int columns = 4;
    std::string photometric = "MONOCHROME2";
    int bitsStored = 12;
    int pixelRepresentation = 0;
    double slope = 1;
    double intercept = 0;
    std::array<double, 3> position{0, 0, 0};
    std::array<double, 6> orientation{1, 0, 0, 0, 1, 0};
    std::array<double, 2> pixelSpacing{1, 1};
    std::string seriesUid = "1.2.826.0.1.3680043.2.1125.1";
    std::string transferSyntax = "1.2.840.10008.1.2.1";  // Explicit VR Little Endian
    std::string modality = "CT";
    int instance = 1;
    bool pixelData = true;
    std::vector<std::uint16_t> stored;  // rows * columns 16-bit stored values, i fastest
};

namespace dicom_bytes_detail {

inline void put16(std::string& out, unsigned v) {
    out.push_back(char(v & 0xff));
    out.push_back(char((v >> 8) & 0xff));
}
inline void put32(std::string& out, std::uint32_t v) {
    put16(out, v & 0xffff);
    put16(out, v >> 16);
}

// One element; value padded to even length (NUL for UI, space for other text VRs).
inline void element(
    std::string& out, unsigned group, unsigned elem, const char* vr, std::string value) {
    const std::string v(vr);
    if (value.size() % 2)
        value.push_back(v == "UI" || v == "OB" ? '\0' : ' ');
    put16(out, group);
    put16(out, elem);
    out.append(vr, 2);
    if (v == "OB" || v == "OW" || v == "SQ" || v == "UN" || v == "UT") {
        put16(out, 0);
        put32(out, std::uint32_t(value.size()));
    } else {
        put16(out, unsigned(value.size()));
    }
    out += value;
}

inline std::string us(unsigned v) {
    std::string s;
    put16(s, v);
    return s;
}

inline std::string ds(std::initializer_list<double> values) {
    std::string s;
    for (double v : values) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", v);
        if (!s.empty())
            s.push_back('\\');
        s += buf;
    }
    return s;
}

}  // namespace dicom_bytes_detail

inline std::string dicomBytes(const DicomSliceSpec& s) {
    using namespace dicom_bytes_detail;
    const std::string sopClass = "1.2.840.10008.5.1.4.1.1.2";  // CT Image Storage
    const std::string sopInstance = s.seriesUid + "." + std::to_string(s.instance);
    std::string meta;
    element(meta, 0x0002, 0x0001, "OB", std::string("\0\1", 2));
    element(meta, 0x0002, 0x0002, "UI", sopClass);
    element(meta, 0x0002, 0x0003, "UI", sopInstance);
    element(meta, 0x0002, 0x0010, "UI", s.transferSyntax);
    std::string out(128, '\0');
    out += "DICM";
    element(out, 0x0002, 0x0000, "UL", [&] {
        std::string v;
        put32(v, std::uint32_t(meta.size()));
        return v;
    }());
    out += meta;
    element(out, 0x0008, 0x0016, "UI", sopClass);
    element(out, 0x0008, 0x0018, "UI", sopInstance);
    element(out, 0x0008, 0x0060, "CS", s.modality);
    element(out, 0x0020, 0x000E, "UI", s.seriesUid);
    element(out, 0x0020, 0x0013, "IS", std::to_string(s.instance));
    const auto& p = s.position;
    element(out, 0x0020, 0x0032, "DS", ds({p[0], p[1], p[2]}));
    const auto& o = s.orientation;
    element(out, 0x0020, 0x0037, "DS", ds({o[0], o[1], o[2], o[3], o[4], o[5]}));
    element(out, 0x0028, 0x0002, "US", us(1));
    element(out, 0x0028, 0x0004, "CS", s.photometric);
    element(out, 0x0028, 0x0010, "US", us(unsigned(s.rows)));
    element(out, 0x0028, 0x0011, "US", us(unsigned(s.columns)));
    element(out, 0x0028, 0x0030, "DS", ds({s.pixelSpacing[0], s.pixelSpacing[1]}));
    element(out, 0x0028, 0x0100, "US", us(16));
    element(out, 0x0028, 0x0101, "US", us(unsigned(s.bitsStored)));
    element(out, 0x0028, 0x0102, "US", us(unsigned(s.bitsStored - 1)));
    element(out, 0x0028, 0x0103, "US", us(unsigned(s.pixelRepresentation)));
    element(out, 0x0028, 0x1052, "DS", ds({s.intercept}));
    element(out, 0x0028, 0x1053, "DS", ds({s.slope}));
    if (s.pixelData) {
        std::string pixels;
        for (int i = 0; i < s.rows * s.columns; ++i) {
            put16(pixels, i < int(s.stored.size()) ? s.stored[std::size_t(i)] : 0);
        }
        element(out, 0x7FE0, 0x0010, "OW", pixels);
    }
    return out;
}

inline void writeDicomSlice(const std::filesystem::path& path, const DicomSliceSpec& spec) {
    std::ofstream(path, std::ios::binary) << dicomBytes(spec);
}

}  // namespace lucent::test
