// DICOM files that made GDCM abort, crash or allocate gigabytes (docs/FUZZING.md): through the
// CLI each must end with one error line and exit 2 or 3, no signal, and a small peak RSS.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "cli_run.h"
#include "support/dicom_bytes.h"

namespace lucent {
namespace {

using namespace cli_test;
namespace fs = std::filesystem;

// `lucent info` on a copy of the reproducer alone in a folder (info reads the file's series,
// so the other reproducers must not be next to it).
BoundedRun infoAlone(const std::string& name, test::TempDir& dir) {
    const fs::path from = test::sourceDir() / "tests/fuzz/corpus/dicom" / name;
    EXPECT_TRUE(fs::exists(from)) << from;
    fs::copy_file(from, dir / name);
    return runMeasured({"info", (dir / name).string()});
}

void expectCleanRefusal(const BoundedRun& r, const fs::path& file) {
    EXPECT_LT(r.exitCode, 128) << "killed by a signal: " << r.err;
    EXPECT_TRUE(r.exitCode == 2 || r.exitCode == 3) << r.exitCode << ": " << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("lucent: " + file.string() + ": ", 0), 0u) << r.err;
}

class DicomCrashFile : public ::testing::TestWithParam<const char*> {};

TEST_P(DicomCrashFile, InfoRefusesWithOneLineAndNoSignal) {
    test::TempDir dir;
    const BoundedRun r = infoAlone(GetParam(), dir);
    expectCleanRefusal(r, dir / GetParam());
    EXPECT_LT(r.peakRssMb, 200) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Fuzz,
                         DicomCrashFile,
                         ::testing::Values("gdcm_assert_acrnema.dcm",
                                           "gdcm_assert_attribute_vr.dcm",
                                           "gdcm_assert_filemeta_467.dcm",
                                           "gdcm_assert_pixmapreader_960.dcm",
                                           "gdcm_assert_spacing_vr.dcm",
                                           "gdcm_segv_rle_decode.dcm",
                                           "gdcm_oom_rle_bytevalue.dcm",
                                           "gdcm_oom_swapped_length.dcm",
                                           "gdcm_assert_attribute_vr_meta.dcm",
                                           "gdcm_assert_spacing_vr_meta.dcm"));

// The two VR reproducers with their group 0002 restored (byte 132 set back to 0x02), so GDCM
// reads them as the RLE files they declare: without the VR check GDCM asserts (exit 134).
TEST(DicomCrash, RowsAndPixelSpacingWithAnotherVrAreRefusedNamingTheTag) {
    test::TempDir dir;
    const BoundedRun rows = infoAlone("gdcm_assert_attribute_vr_meta.dcm", dir);
    EXPECT_EQ(rows.exitCode, 2) << rows.err;
    EXPECT_NE(rows.err.find("(0028,0010) has VR DS, not US"), std::string::npos) << rows.err;
    const BoundedRun spacing = infoAlone("gdcm_assert_spacing_vr_meta.dcm", dir);
    EXPECT_EQ(spacing.exitCode, 2) << spacing.err;
    EXPECT_NE(spacing.err.find("(0028,0030) has VR CS, not DS"), std::string::npos) << spacing.err;
}

// A valid synthetic image whose element `tag` (4 bytes, little endian) is rewritten with `vr`.
// Lucent decodes this native grayscale file itself, so main read it (exit 0); the check refuses
// it anyway because an RGB, 32-bit or compressed file with the same header goes to GDCM.
fs::path imageWithVr(test::TempDir& dir, const std::string& tag, const char* vr) {
    std::string bytes = test::dicomFile(test::DicomImage{});
    const std::size_t at = bytes.find(tag, 132);
    EXPECT_NE(at, std::string::npos);
    bytes[at + 4] = vr[0];
    bytes[at + 5] = vr[1];
    const fs::path file = dir / "vr.dcm";
    std::ofstream(file, std::ios::binary) << bytes;
    return file;
}

TEST(DicomCrash, NativePixelSpacingWithAnotherVrIsRefused) {
    test::TempDir dir;
    const fs::path file = imageWithVr(dir, std::string("\x28\x00\x30\x00", 4), "SH");
    expectCleanRefusal(runMeasured({"info", file.string()}), file);
}

TEST(DicomCrash, NativeRowsWithAnotherVrIsRefused) {
    test::TempDir dir;
    const fs::path file = imageWithVr(dir, std::string("\x28\x00\x10\x00", 4), "SS");
    expectCleanRefusal(runMeasured({"info", file.string()}), file);
}

TEST(DicomCrash, PaletteWithATruncatedNameIsUnsupported) {
    test::TempDir dir;
    const BoundedRun r = infoAlone("gdcm_assert_pixmapreader_960.dcm", dir);
    EXPECT_EQ(r.exitCode, 3) << r.err;
}

TEST(DicomCrash, EightByteImplicitMetaElementWithoutPreambleIsCutOff) {
    test::TempDir dir;
    const fs::path file = dir / "meta.dcm";
    std::ofstream(file, std::ios::binary) << std::string("\x02\x00\x40\x00\x00\x00\x00\x00", 8);
    const BoundedRun r = runMeasured({"info", file.string()});
    expectCleanRefusal(r, file);
    EXPECT_EQ(r.exitCode, 2) << r.err;
}

}  // namespace
}  // namespace lucent
