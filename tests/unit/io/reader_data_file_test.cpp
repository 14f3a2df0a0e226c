// Detached data files (.mhd ElementDataFile, .nhdr "data file") must stay inside the header's
// folder unless ReadOptions::allowExternalData: absolute paths, ".." and symbolic links that
// lead out are refused (InvalidFormat, naming the header and the data file).
#include <gtest/gtest.h>
#include <lucent/io/metaimage.h>
#include <lucent/io/nrrd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/test_support.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

void writeText(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
}

std::string nhdr(const std::string& dataFile) {
    return "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: " +
           dataFile + "\n";
}

std::string mhd(const std::string& dataFile) {
    return "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = "
           "MET_UCHAR\nElementDataFile = " +
           dataFile + "\n";
}

struct Layout {
    test::TempDir root;
    fs::path headers = root / "headers";
    fs::path outside = root / "secret.raw";  // beside, not inside, the header folder
    Layout() {
        fs::create_directories(headers / "sub");
        writeText(outside, "ABCDEFGH");
        writeText(headers / "sub" / "inside.raw", "abcdefgh");
        fs::create_symlink(outside, headers / "link.raw");
    }
};

void expectRefused(const Result<Volume>& r, const std::string& name) {
    ASSERT_FALSE(r) << name << " was read";
    EXPECT_EQ(r.error().code, ErrorCode::InvalidFormat) << r.error().describe();
    EXPECT_NE(r.error().message.find(name), std::string::npos) << r.error().describe();
    EXPECT_NE(r.error().message.find("--allow-external-data"), std::string::npos)
        << r.error().describe();
}

TEST(ReaderDataFile, OutsideTheHeaderFolderIsRefusedUnlessAllowed) {
    Layout l;
    const std::string names[] = {l.outside.string(), "../secret.raw", "sub/../../secret.raw",
                                 "link.raw"};
    for (const std::string& name : names) {
        writeText(l.headers / "a.nhdr", nhdr(name));
        writeText(l.headers / "a.mhd", mhd(name));
        expectRefused(readNrrd(l.headers / "a.nhdr"), name);
        expectRefused(readMetaImage(l.headers / "a.mhd"), name);
        ReadOptions allow;
        allow.allowExternalData = true;
        auto n = readNrrd(l.headers / "a.nhdr", allow);
        ASSERT_TRUE(n) << n.error().describe();
        EXPECT_EQ(n->value(0, 0, 0), 'A');
        auto m = readMetaImage(l.headers / "a.mhd", allow);
        ASSERT_TRUE(m) << m.error().describe();
        EXPECT_EQ(m->value(1, 0, 0), 'B');
    }
}

TEST(ReaderDataFile, SubFoldersAndPatternsInsideTheFolderStillRead) {
    Layout l;
    writeText(l.headers / "a.nhdr", nhdr("sub/inside.raw"));
    auto n = readNrrd(l.headers / "a.nhdr");
    ASSERT_TRUE(n) << n.error().describe();
    EXPECT_EQ(n->value(0, 0, 0), 'a');
    writeText(l.headers / "a.mhd", mhd("./sub/inside.raw"));
    auto m = readMetaImage(l.headers / "a.mhd");
    ASSERT_TRUE(m) << m.error().describe();
    // A LIST and a %d pattern whose second name leads out are refused as a whole.
    writeText(l.headers / "part1.raw", "abcd");
    writeText(l.headers / "l.nhdr", nhdr("LIST 2") + "part1.raw\n../secret.raw\n");
    expectRefused(readNrrd(l.headers / "l.nhdr"), "../secret.raw");
    writeText(l.headers / "p.mhd", mhd("../headers/part%d.raw 1 2 1 2D"));
    writeText(l.headers / "part2.raw", "efgh");
    auto p = readMetaImage(l.headers / "p.mhd");
    ASSERT_TRUE(p) << p.error().describe();  // leaves and re-enters the folder: inside
}

}  // namespace
}  // namespace lucent::io
