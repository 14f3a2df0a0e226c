// One line, the right exit code: every failing run prints exactly one `lucent:` line (no
// library noise from CLI11, libjpeg, libpng, libtiff, GDCM/OpenJPEG before it), successful runs
// print only `lucent: warning:` lines, and the exit code is one DESIGN.md documents.
#include <gtest/gtest.h>
#include <lucent/io/png_writer.h>

#include <cmath>
#include <fstream>
#include <set>
#include <vector>

#include "cli_run.h"
#include "support/dicom_slice_bytes.h"

namespace lucent::cli_test {
namespace {

namespace fs = std::filesystem;

// Every stderr line is Lucent's own; a failure has exactly one.
void expectClean(const RunResult& r, const std::string& what) {
    std::istringstream lines(r.err);
    std::string line;
    while (std::getline(lines, line)) {
        EXPECT_EQ(line.rfind("lucent: ", 0), 0u) << what << ": library noise on stderr: " << line;
        if (r.exitCode == 0) {
            EXPECT_EQ(line.rfind("lucent: warning: ", 0), 0u) << what << ": " << line;
        }
    }
    if (r.exitCode != 0) {
        EXPECT_EQ(lineCount(r.err), 1) << what << ":\n" << r.err;
    }
    static const std::set<int> documented{0, 1, 2, 3, 4};
    EXPECT_TRUE(documented.count(r.exitCode)) << what << ": exit " << r.exitCode;
}

TEST(Messages, EveryRobustnessDicomFileGivesOneLineOrWarningsOnly) {
    const auto dir = test::sharedData("dicom_robustness");
    if (!dir)
        GTEST_SKIP() << "shared dicom_robustness data not found";
    int files = 0;
    for (const auto& entry : fs::recursive_directory_iterator(*dir)) {
        if (!entry.is_regular_file())
            continue;
        ++files;
        const RunResult r = runLucent("info --threads 1 " + quote(entry.path().string()));
        expectClean(r, entry.path().string());
        // Nothing here is an internal error or a usage error.
        EXPECT_TRUE(r.exitCode == 0 || r.exitCode == 2 || r.exitCode == 3)
            << entry.path() << ": exit " << r.exitCode << "\n"
            << r.err;
    }
    EXPECT_GT(files, 100);
}

void writePng(const fs::path& path, std::uint8_t value) {
    std::vector<std::uint8_t> pixels(16, value);
    ASSERT_TRUE(io::writePng(path, 4, 4, 1, pixels));
}

test::DicomSliceSpec slice(int k) {
    test::DicomSliceSpec s;
    s.position = {0, 0, double(k)};
    s.instance = k + 1;
    s.stored.assign(16, 100);
    return s;
}

struct Case {
    std::string name;
    fs::path input;
    std::set<int> exits;
    std::string extra;  // e.g. --spacing for image stacks, so no "no spacing" warning precedes
};

TEST(Messages, CorruptFixturesGiveOneLineAndTheDocumentedExitCode) {
    test::TempDir tmp;
    std::vector<Case> cases;
    auto folder = [&](const std::string& name) {
        fs::create_directory(tmp / name);
        return tmp / name;
    };
    {  // a zero-byte JPEG among PNGs
        const fs::path d = folder("zero_jpeg");
        writePng(d / "a.png", 1);
        std::ofstream(d / "b.jpg").flush();
        writePng(d / "c.png", 3);
        cases.push_back({"zero-byte jpeg", d, {2}, " --spacing 1,1,1"});
    }
    {  // JPEG magic and nothing decodable after it
        const fs::path d = folder("bad_jpeg");
        writePng(d / "a.png", 1);
        std::ofstream(d / "b.jpg", std::ios::binary)
            << std::string("\xFF\xD8\xFF\xE0\x00\x10JFIF\0garbage", 18);
        cases.push_back({"corrupt jpeg", d, {2}, " --spacing 1,1,1"});
    }
    {  // a PNG cut in half
        const fs::path d = folder("cut_png");
        writePng(d / "a.png", 1);
        std::ifstream in(d / "a.png", std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
        std::ofstream(d / "b.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
        cases.push_back({"truncated png", d, {2}, " --spacing 1,1,1"});
    }
    {  // as many DICOM files as images
        const fs::path d = folder("tie");
        writePng(d / "a.png", 1);
        test::writeDicomSlice(d / "b.dcm", slice(0));
        cases.push_back({"dicom/image tie", d, {2}, ""});
    }
    {  // an unknown transfer syntax: a feature, not a broken file
        test::DicomSliceSpec s = slice(0);
        s.transferSyntax = "1.2.840.10008.1.2.4.999";
        test::writeDicomSlice(tmp / "unknown_ts.dcm", s);
        cases.push_back({"unknown transfer syntax", tmp / "unknown_ts.dcm", {3}, ""});
    }
    {  // an 84 degree shear
        const fs::path d = folder("sheared");
        for (int k = 0; k < 4; ++k) {
            test::DicomSliceSpec s = slice(k);
            s.position = {0, k * std::tan(84 * M_PI / 180), double(k)};
            test::writeDicomSlice(d / ("s" + std::to_string(k) + ".dcm"), s);
        }
        cases.push_back({"sheared series", d, {3}, ""});
    }
    {  // MONOCHROME1 and MONOCHROME2 in one series
        const fs::path d = folder("mixed_photometric");
        for (int k = 0; k < 3; ++k) {
            test::DicomSliceSpec s = slice(k);
            s.photometric = k == 1 ? "MONOCHROME1" : "MONOCHROME2";
            test::writeDicomSlice(d / ("s" + std::to_string(k) + ".dcm"), s);
        }
        cases.push_back({"mixed photometric", d, {3}, ""});
    }
    {  // a DICOM file cut inside PixelData
        const std::string bytes = test::dicomBytes(slice(0));
        std::ofstream(tmp / "cut.dcm", std::ios::binary) << bytes.substr(0, bytes.size() - 10);
        cases.push_back({"truncated dicom", tmp / "cut.dcm", {2}, ""});
    }
    for (const Case& c : cases) {
        for (const char* command : {"info", "convert"}) {
            const std::string out = (tmp / (c.name + ".nrrd")).string();
            const std::string args = std::string(command) + " " + quote(c.input.string()) +
                                     (std::string(command) == "convert" ? " " + quote(out) : "") +
                                     c.extra;
            const RunResult r = runLucent(args);
            expectClean(r, c.name + " (" + command + ")");
            EXPECT_TRUE(c.exits.count(r.exitCode))
                << c.name << " (" << command << "): exit " << r.exitCode << "\n"
                << r.err;
            EXPECT_NE(r.err.find(c.input.filename().string()), std::string::npos)
                << c.name << ": the line names the file: " << r.err;
        }
    }
}

TEST(Messages, ParseErrorsAreOneLineAndExitOne) {
    for (const char* args : {"info", "info --no-such-option x", "render",
                             "slice x.nii -o o.png --invert maybe", "no-such-command", ""}) {
        const RunResult r = runLucent(args);
        EXPECT_EQ(r.exitCode, 1) << args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << args << ":\n" << r.err;
        EXPECT_EQ(r.err.rfind("lucent: ", 0), 0u) << args << ": " << r.err;
        EXPECT_NE(r.err.find("--help)"), std::string::npos) << args << ": " << r.err;
    }
    const RunResult missing = runLucent("info");
    EXPECT_NE(missing.err.find("(see lucent info --help)"), std::string::npos) << missing.err;
}

TEST(Messages, HelpAndVersionAreUnchanged) {
    const RunResult help = runLucent("info --help");
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_NE(help.out.find("INPUT"), std::string::npos) << help.out;
    EXPECT_TRUE(help.err.empty()) << help.err;
    const RunResult version = runLucent("--version");
    EXPECT_EQ(version.exitCode, 0);
    EXPECT_NE(version.out.find("lucent"), std::string::npos);
}

TEST(Messages, ScreenshotIntoAMissingFolderExitsTwo) {
    const fs::path viewer = fs::path(LUCENT_CLI_PATH).parent_path() / "lucent-view";
    if (!fs::exists(viewer))
        GTEST_SKIP() << "lucent-view not built";
    test::TempDir tmp;
    const RunResult r = runLucent("view " + quote((tmp / "in.nii").string()) + " --screenshot " +
                                  quote((tmp / "missing" / "shot.png").string()));
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
}

}  // namespace
}  // namespace lucent::cli_test
