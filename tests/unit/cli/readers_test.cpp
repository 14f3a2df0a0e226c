// The readers as a user meets them through the CLI: detached data files outside the header's
// folder, headers promising more pixels than the file holds (with the peak memory of the run
// measured), NIfTI loads bounded by the volume, and the exit code and one line of each refusal.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "cli_run.h"
#include "support/dicom_bytes.h"

namespace lucent {
namespace {

using namespace cli_test;
namespace fs = std::filesystem;

void writeText(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
}

TEST(CliReaders, DetachedDataFileOutsideTheFolderExitsTwoNamingBoth) {
    test::TempDir dir;
    fs::create_directories(dir / "in");
    writeText(dir / "secret.raw", std::string(8, 'S'));
    const fs::path header = dir / "in" / "x.nhdr";
    writeText(header,
              "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: "
              "../secret.raw\n");
    RunResult r = runLucent("info " + quote(header.string()));
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(header.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("../secret.raw"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--allow-external-data"), std::string::npos) << r.err;
    RunResult allowed = runLucent("info --allow-external-data " + quote(header.string()));
    EXPECT_EQ(allowed.exitCode, 0) << allowed.err;

    const fs::path mhd = dir / "in" / "x.mhd";
    writeText(mhd, "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = " +
                       (dir / "secret.raw").string() + "\n");
    RunResult m =
        runLucent("convert " + quote(mhd.string()) + " " + quote((dir / "out.nii").string()));
    EXPECT_EQ(m.exitCode, 2) << m.err;
    EXPECT_FALSE(fs::exists(dir / "out.nii"));
}

TEST(CliReaders, MillionFramesInANineKilobyteFileFailBeforeAllocating) {
    test::TempDir dir;
    const fs::path file = dir / "frames.dcm";
    test::DicomImage im;
    im.frames = "1000000";
    test::writeDicomFile(file, im);
    ASSERT_LT(fs::file_size(file), 10000u);
    BoundedRun r = runMeasured({"info", file.string()});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("frames.dcm"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("PixelData holds 8192 bytes"), std::string::npos) << r.err;
    EXPECT_LT(r.peakRssMb, 200) << r.err;
}

TEST(CliReaders, SeriesOfTwentyMillionFrameFilesFailsBeforeAllocating) {
    test::TempDir dir;
    for (int i = 0; i < 20; ++i) {
        test::DicomImage im;
        im.frames = "1000000";
        im.z = i * 2.5;
        test::writeDicomFile(dir / ("f" + std::to_string(i) + ".dcm"), im);
    }
    BoundedRun r = runMeasured({"info", dir.path().string()});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("PixelData holds"), std::string::npos) << r.err;
    EXPECT_LT(r.peakRssMb, 200) << r.err;
}

TEST(CliReaders, SeriesLargerThanMaxMemoryIsRefusedBeforeAllocating) {
    // 20 honest files of 512x512x10 frames: 100 MiB of int16 in total, over a 50 MiB limit.
    test::TempDir dir;
    for (int i = 0; i < 20; ++i) {
        test::DicomImage im;
        im.rows = im.columns = 512;
        im.frames = "10";
        im.z = i * 50.0;
        im.pixelBytes = 512u * 512u * 2u * 10u;
        test::writeDicomFile(dir / ("f" + std::to_string(i) + ".dcm"), im);
    }
    BoundedRun r = runMeasured({"info", "--max-memory", "50", dir.path().string()});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("memory limit"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(dir.path().string()), std::string::npos) << r.err;
    EXPECT_LT(r.peakRssMb, 50) << r.err;
}

TEST(CliReaders, DicomSliceFarAwayIsRefusedWithOneLine) {
    for (const char* z : {"1e300", "1e8"}) {
        test::TempDir dir;
        for (int i = 0; i < 4; ++i) {
            test::DicomImage im;
            im.z = i;
            if (i == 3)
                im.zText = z;
            test::writeDicomFile(dir / ("s" + std::to_string(i) + ".dcm"), im);
        }
        BoundedRun r = runMeasured({"info", dir.path().string()});
        EXPECT_EQ(r.exitCode, 2) << z << ": " << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_EQ(r.err.find("-9223372036854775807"), std::string::npos) << r.err;
        EXPECT_LT(r.peakRssMb, 200) << r.err;
    }
}

TEST(CliReaders, DicomRowsZeroSaysSo) {
    test::TempDir dir;
    const fs::path file = dir / "rows0.dcm";
    test::DicomImage im;
    im.rows = 0;
    test::writeDicomFile(file, im);
    RunResult r = runLucent("info " + quote(file.string()));
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("Rows is 0"), std::string::npos) << r.err;
}

TEST(CliReaders, DicomPixelSpacingOutOfRangeIsRefused) {
    for (const char* ps : {"1e30\\1e30", "1e-38\\1e-38"}) {
        test::TempDir dir;
        const fs::path file = dir / "ps.dcm";
        test::DicomImage im;
        im.pixelSpacing = ps;
        test::writeDicomFile(file, im);
        RunResult r = runLucent("info " + quote(file.string()));
        EXPECT_EQ(r.exitCode, 2) << ps << ": " << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_NE(r.err.find("PixelSpacing"), std::string::npos) << r.err;
    }
}

TEST(CliReaders, UnknownTransferSyntaxIsUnsupported) {
    test::TempDir dir;
    const fs::path file = dir / "ts.dcm";
    test::DicomImage im;
    im.transferSyntax = "1.2.3.4.5.6.7.8.9";
    test::writeDicomFile(file, im);
    RunResult r = runLucent("info " + quote(file.string()));
    EXPECT_EQ(r.exitCode, 3) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("1.2.3.4.5.6.7.8.9"), std::string::npos) << r.err;
}

// A NIfTI-1 file of nx x ny x nz int16 voxels (value pattern i % 2000 - 1000), plain or gzip,
// written in slabs so the test itself stays small; slope != 1 makes the reader convert.
void writeNifti(const fs::path& p, int nx, int ny, int nz, bool gz, float slope = 0) {
    std::string header(352, '\0');
    auto put = [&](std::size_t off, auto v) { std::memcpy(header.data() + off, &v, sizeof v); };
    put(0, std::int32_t(348));
    const std::int16_t dim[8] = {3, std::int16_t(nx), std::int16_t(ny), std::int16_t(nz), 1, 1, 1,
                                 1};
    for (int i = 0; i < 8; ++i) put(40 + 2 * i, dim[i]);
    put(70, std::int16_t(4));   // int16
    put(72, std::int16_t(16));  // bitpix
    for (int i = 0; i < 4; ++i) put(76 + 4 * i, 1.0f);
    put(108, 352.0f);
    put(112, slope);
    std::memcpy(header.data() + 344, "n+1", 4);
    gzFile out = gzopen(p.c_str(), gz ? "wb1" : "wbT");
    gzwrite(out, header.data(), unsigned(header.size()));
    std::vector<std::int16_t> slab(std::size_t(nx) * ny);
    for (int k = 0; k < nz; ++k) {
        for (std::size_t i = 0; i < slab.size(); ++i) slab[i] = std::int16_t((i + k) % 2000 - 1000);
        gzwrite(out, slab.data(), unsigned(slab.size() * sizeof(std::int16_t)));
    }
    gzclose(out);
}

TEST(CliReaders, NiftiLoadPeaksNearTheVolumeSize) {
    // 512x512x256 int16: 128 MiB of voxels. Before the streaming reader the peak was ~2x.
    test::TempDir dir;
    const long volumeKiB = 512L * 512 * 256 * 2 / 1024;
    for (bool gz : {false, true}) {
        const fs::path p = dir / (gz ? "v.nii.gz" : "v.nii");
        writeNifti(p, 512, 512, 256, gz);
        BoundedRun r = runMeasured({"info", p.string()});
        ASSERT_EQ(r.exitCode, 0) << r.err;
        EXPECT_LT(r.peakRssMb * 1024.0, 1.3 * double(volumeKiB))
            << p << ": peak " << r.peakRssMb << " MiB";
        // --max-memory bounds the peak: a limit just above the volume is enough.
        BoundedRun bounded = runMeasured({"info", "--max-memory", "140", p.string()});
        EXPECT_EQ(bounded.exitCode, 0) << bounded.err;
        fs::remove(p);
    }
    // Scaled values become float32 (256 MiB), converted in chunks: still ~1x the output.
    const fs::path scaled = dir / "scaled.nii.gz";
    writeNifti(scaled, 512, 512, 256, true, 0.5f);
    BoundedRun r = runMeasured({"info", scaled.string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_LT(r.peakRssMb * 1024.0, 1.3 * double(2 * volumeKiB))
        << "peak " << r.peakRssMb << " MiB";
}

}  // namespace
}  // namespace lucent
