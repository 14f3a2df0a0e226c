// io::AtomicFile, io::AtomicFolder, the temporaries registry and the output guard.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <lucent/io/atomic_folder.h>
#include <lucent/io/file_util.h>
#include <lucent/io/metaimage.h>
#include <lucent/io/output_guard.h>
#include <lucent/io/temporaries.h>
#include <support/test_support.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace lucent {

namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::size_t entries(const fs::path& dir) {
    return std::size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

bool isFrame(const std::string& name) {
    return name.rfind("f", 0) == 0;
}

}  // namespace

TEST(AtomicFile, CommitReplacesAndAbandonLeavesNothing) {
    test::TempDir dir;
    const fs::path out = dir / "out.bin";
    std::ofstream(out) << "old";
    {
        auto f = io::AtomicFile::create(out);
        ASSERT_TRUE(f) << f.error().describe();
        f->write(std::string("new"));
        EXPECT_EQ(read(out), "old");  // not visible before commit
    }
    EXPECT_EQ(read(out), "old");
    EXPECT_EQ(entries(dir.path()), 1u);
    auto f = io::AtomicFile::create(out);
    ASSERT_TRUE(f);
    f->write(std::string("new"));
    ASSERT_TRUE(f->commit());
    EXPECT_EQ(read(out), "new");
    EXPECT_EQ(entries(dir.path()), 1u);
}

// The devices are reached through symlinks in a test folder: a regression replaces the
// link, never the machine's /dev/full or /dev/null.
TEST(AtomicFile, DevFullIsADiskFullError) {
    test::TempDir dir;
    fs::create_symlink("/dev/full", dir / "full");
    auto f = io::AtomicFile::create(dir / "full");
    ASSERT_TRUE(f) << f.error().describe();
    EXPECT_TRUE(f->direct());
    f->write(std::string(1 << 16, 'x'));
    auto done = f->commit();
    ASSERT_FALSE(done);
    EXPECT_EQ(done.error().code, ErrorCode::Io);
    EXPECT_NE(done.error().message.find("No space left on device"), std::string::npos)
        << done.error().message;
    EXPECT_TRUE(fs::is_symlink(dir / "full"));
    EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(AtomicFile, DevNullIsWrittenInPlace) {
    test::TempDir dir;
    fs::create_symlink("/dev/null", dir / "null");
    auto f = io::AtomicFile::create(dir / "null");
    ASSERT_TRUE(f);
    f->write(std::string("bytes"));
    EXPECT_TRUE(f->commit());
    EXPECT_TRUE(fs::is_symlink(dir / "null"));
    struct stat st {};
    ASSERT_EQ(::stat("/dev/null", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST(AtomicFile, FifoIsWrittenInPlaceOrRefusedWithoutAReader) {
    test::TempDir dir;
    const fs::path fifo = dir / "pipe";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    auto lonely = io::AtomicFile::create(fifo);  // must not block
    ASSERT_FALSE(lonely);
    EXPECT_NE(lonely.error().message.find("FIFO"), std::string::npos);
    const int readEnd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
    ASSERT_GE(readEnd, 0);
    auto f = io::AtomicFile::create(fifo);
    ASSERT_TRUE(f) << f.error().describe();
    f->write(std::string("hello"));
    ASSERT_TRUE(f->commit());
    char buffer[16] = {};
    EXPECT_EQ(::read(readEnd, buffer, sizeof buffer), 5);
    ::close(readEnd);
    EXPECT_EQ(std::string(buffer), "hello");
    struct stat st {};
    ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));
    EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(AtomicFile, FolderIsRefused) {
    test::TempDir dir;
    auto f = io::AtomicFile::create(dir.path());
    ASSERT_FALSE(f);
    EXPECT_EQ(f.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(f.error().message.find("folder"), std::string::npos);
}

TEST(AtomicFile, RemoveTemporariesDeletesWritesInProgress) {
    test::TempDir dir;
    auto f = io::AtomicFile::create(dir / "a.bin");
    ASSERT_TRUE(f);
    auto folder = io::AtomicFolder::create(dir / "frames", isFrame);
    ASSERT_TRUE(folder);
    std::ofstream(folder->path() / "f1") << "x";
    EXPECT_EQ(entries(dir.path()), 2u);  // a.bin.tmp-PID and frames.tmp-PID
    io::removeTemporaries();             // what the CLI's SIGTERM handler calls
    EXPECT_EQ(entries(dir.path()), 0u);
}

// An OME-Zarr pyramid is written as nested folders (level/z/y/x): a SIGTERM removes them all.
TEST(AtomicFolder, SignalCleanUpRemovesNestedFolders) {
    test::TempDir dir;
    auto folder =
        io::AtomicFolder::create(dir / "p.ome.zarr", [](const std::string&) { return true; });
    ASSERT_TRUE(folder) << folder.error().describe();
    const fs::path chunk = folder->path() / "0" / "1" / "2";
    fs::create_directories(chunk);
    std::ofstream(chunk / "3") << "x";
    std::ofstream(folder->path() / ".zattrs") << "{}";
    EXPECT_EQ(entries(dir.path()), 1u);
    io::removeTemporaries();
    EXPECT_EQ(entries(dir.path()), 0u);
}

TEST(AtomicFolder, ReplacesOnlyAnEarlierOutputOfItsKind) {
    test::TempDir dir;
    const fs::path target = dir / "frames";
    for (int run = 0; run < 2; ++run) {
        auto folder = io::AtomicFolder::create(target, isFrame);
        ASSERT_TRUE(folder) << folder.error().describe();
        for (int i = 0; i < 3 - run; ++i)
            std::ofstream(folder->path() / ("f" + std::to_string(i))) << run;
        EXPECT_FALSE(fs::exists(target) && run == 0);
        ASSERT_TRUE(folder->commit());
    }
    EXPECT_EQ(entries(target), 2u);  // no stale file of the first run
    EXPECT_EQ(read(target / "f0"), "1");
    std::ofstream(target / "mine.txt") << "keep";
    auto refused = io::AtomicFolder::create(target, isFrame);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().code, ErrorCode::InvalidArgument);
    EXPECT_EQ(read(target / "mine.txt"), "keep");
    EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(OutputGuard, ComparesFilesByIdentity) {
    test::TempDir dir;
    const fs::path in = dir / "in.mhd";
    std::ofstream(in) << "ObjectType = Image\nNDims = 3\nElementDataFile = data.raw\n";
    std::ofstream(dir / "data.raw") << "voxels";
    fs::create_hard_link(dir / "data.raw", dir / "hard.raw");
    fs::create_directory(dir / "sub");
    fs::create_symlink(dir.path(), dir / "sub" / "up");
    EXPECT_FALSE(io::checkOutputs({in}, {{in}}));
    EXPECT_FALSE(io::checkOutputs({in}, {{dir / "data.raw"}}));
    EXPECT_FALSE(io::checkOutputs({in}, {{dir / "hard.raw"}}));
    EXPECT_FALSE(io::checkOutputs({in}, {{dir / "sub" / "up" / "in.mhd"}}));
    EXPECT_FALSE(io::checkOutputs({dir / "sub"}, {{dir / "sub" / "x.png"}}));
    EXPECT_FALSE(io::checkOutputs({dir / "*.raw"}, {{dir / "new.raw"}}));
    EXPECT_FALSE(io::checkOutputs({}, {{dir / "a.png"}, {dir / "a.png"}}));
    EXPECT_FALSE(io::checkOutputs({}, {{dir.path()}}));  // a folder is not a file name
    EXPECT_FALSE(io::checkOutputs({}, {{dir / "frames", true}, {dir / "frames" / "a.gif"}}));
    EXPECT_TRUE(io::checkOutputs({in}, {{dir / "out.nii"}}));
    EXPECT_TRUE(io::checkOutputs({in}, {{dir / "new"}}));
    EXPECT_TRUE(io::checkOutputExtension(dir / "A.PNG", {".png"}, "PNG"));
    EXPECT_FALSE(io::checkOutputExtension(dir / "a.jpg", {".png"}, "PNG"));
    EXPECT_TRUE(io::checkOutputExtension("/dev/null", {".png"}, "PNG"));
}

}  // namespace lucent

namespace lucent {

// Each write of a .mhd gets its own data file; the one the replaced header named goes, and a
// data file Lucent did not name ("out.raw") is never removed.
TEST(MetaImagePair, EachWriteHasItsOwnDataFileAndTheOldOneGoes) {
    test::TempDir dir;
    VolumeGeometry g;
    g.dims = {4, 3, 2};
    g.spacingMm = {1, 1, 1};
    auto volume = Volume::create(g, VoxelType::UInt8);
    ASSERT_TRUE(volume);
    const fs::path mhd = dir / "out.mhd";
    std::ofstream(dir / "out.raw") << "user data";
    std::vector<fs::path> dataFiles;
    for (int i = 0; i < 3; ++i) {
        ASSERT_TRUE(io::writeMetaImage(*volume, mhd));
        const auto data = io::detachedDataFiles(mhd);
        ASSERT_TRUE(data && data->size() == 1);
        EXPECT_TRUE(io::isMetaImageDataFileOf(mhd, data->front())) << data->front();
        EXPECT_EQ(fs::file_size(data->front()), 24u);
        dataFiles.push_back(data->front());
    }
    EXPECT_NE(dataFiles[0], dataFiles[1]);
    EXPECT_EQ(entries(dir.path()), 3u);  // out.mhd, its data file, the user's out.raw
    EXPECT_EQ(read(dir / "out.raw"), "user data");
    EXPECT_TRUE(fs::exists(dataFiles[2]));
    EXPECT_FALSE(fs::exists(dataFiles[0]));
}

}  // namespace lucent
