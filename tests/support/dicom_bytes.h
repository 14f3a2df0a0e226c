// Hand-made DICOM files for reader tests: explicit VR little endian elements written byte by
// byte, so a test can state a header that disagrees with its PixelData (e.g. a million frames
// in a 9 KB file) — something a well-behaved writer refuses to produce.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace lucent::test {

struct DicomBytes {
    std::string data;

    void element(std::uint16_t group,
                 std::uint16_t elem,
                 const char* vr,
                 const std::string& value) {
        std::string v = value;
        const bool binary = vr[0] == 'O' || (vr[0] == 'U' && (vr[1] == 'S' || vr[1] == 'L'));
        if (v.size() % 2)
            v += (std::string(vr) == "UI" || binary) ? '\0' : ' ';
        put16(group);
        put16(elem);
        data.append(vr, 2);
        const bool longLength = std::string(vr) == "OB" || std::string(vr) == "OW" ||
                                std::string(vr) == "SQ" || std::string(vr) == "UN" ||
                                std::string(vr) == "UT";
        if (longLength) {
            data.append(2, '\0');
            put32(std::uint32_t(v.size()));
        } else {
            put16(std::uint16_t(v.size()));
        }
        data += v;
    }
    void us(std::uint16_t group, std::uint16_t elem, std::uint16_t value) {
        element(group, elem, "US", std::string{char(value & 0xff), char(value >> 8)});
    }
    void put16(std::uint16_t v) { data += std::string{char(v & 0xff), char(v >> 8)}; }
    void put32(std::uint32_t v) {
        for (int i = 0; i < 4; ++i) data += char((v >> (8 * i)) & 0xff);
    }
};

struct DicomImage {
    int rows = 64;
    int columns = 64;
    std::string frames;  // NumberOfFrames, empty for none
    double z = 0;        // ImagePositionPatient z
    std::string zText;   // overrides z when set (e.g. "1e300")
    std::string pixelSpacing = "1\\1";
    std::string seriesUid = "1.2.3.4";
    std::string transferSyntax = "1.2.840.10008.1.2.1";
    std::size_t pixelBytes = 64 * 64 * 2;  // bytes of PixelData actually stored
    int bitsAllocated = 16;
};

// An uncompressed MONOCHROME2 CT image (16-bit unless bitsAllocated says otherwise).
inline std::string dicomFile(const DicomImage& im) {
    DicomBytes meta;
    meta.element(0x0002, 0x0001, "OB", std::string("\0\1", 2));
    meta.element(0x0002, 0x0002, "UI", "1.2.840.10008.5.1.4.1.1.2");
    meta.element(0x0002, 0x0003, "UI", "1.2.3.4.5." + std::to_string(int(im.z * 10) & 0xffff));
    meta.element(0x0002, 0x0010, "UI", im.transferSyntax);
    DicomBytes f;
    f.data.assign(128, '\0');
    f.data += "DICM";
    DicomBytes groupLength;
    groupLength.element(
        0x0002, 0x0000, "UL",
        std::string{char(meta.data.size() & 0xff), char((meta.data.size() >> 8) & 0xff), 0, 0});
    f.data += groupLength.data + meta.data;
    f.element(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.2");
    f.element(0x0008, 0x0060, "CS", "CT");
    f.element(0x0020, 0x000e, "UI", im.seriesUid);
    const std::string z = im.zText.empty() ? std::to_string(im.z) : im.zText;
    f.element(0x0020, 0x0032, "DS", "0\\0\\" + z);
    f.element(0x0020, 0x0037, "DS", "1\\0\\0\\0\\1\\0");
    f.us(0x0028, 0x0002, 1);
    f.element(0x0028, 0x0004, "CS", "MONOCHROME2");
    if (!im.frames.empty())
        f.element(0x0028, 0x0008, "IS", im.frames);
    f.us(0x0028, 0x0010, std::uint16_t(im.rows));
    f.us(0x0028, 0x0011, std::uint16_t(im.columns));
    f.element(0x0028, 0x0030, "DS", im.pixelSpacing);
    f.us(0x0028, 0x0100, std::uint16_t(im.bitsAllocated));
    f.us(0x0028, 0x0101, std::uint16_t(im.bitsAllocated));
    f.us(0x0028, 0x0102, std::uint16_t(im.bitsAllocated - 1));
    f.us(0x0028, 0x0103, 1);
    f.element(0x7fe0, 0x0010, "OW", std::string(im.pixelBytes, '\x01'));
    return f.data;
}

inline void writeDicomFile(const std::filesystem::path& p, const DicomImage& im) {
    std::ofstream out(p, std::ios::binary);
    out << dicomFile(im);
}

}  // namespace lucent::test
