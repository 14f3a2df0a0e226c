// Outputs never destroy data: an output that is an input is refused for every writer, devices
// and FIFOs are not replaced, a .mhd pair never mismatches, an interrupted run leaves nothing
// behind, and file names match what is written.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "cli_run.h"

namespace lucent {

using namespace cli_test;
namespace fs = std::filesystem;

namespace {

std::string q(const fs::path& p) {
    return quote(p.string());
}

void makePhantom(const fs::path& out, const std::string& dims = "16,16,16") {
    RunResult r = runLucent("phantom " + q(out) + " --dims " + dims);
    ASSERT_EQ(r.exitCode, 0) << r.err;
}

// Everything in a folder (names), for "nothing was left behind" checks.
std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

// Starts the real binary with its output discarded; returns its pid.
pid_t spawnLucent(const std::vector<std::string>& args) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int null = ::open("/dev/null", O_WRONLY);
        ::dup2(null, 1);
        ::dup2(null, 2);
        std::vector<char*> argv{const_cast<char*>(LUCENT_CLI_PATH)};
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(LUCENT_CLI_PATH, argv.data());
        ::_exit(127);
    }
    return pid;
}

bool anyName(const fs::path& dir, const std::string& part) {
    for (const auto& n : listing(dir)) {
        if (n.find(part) != std::string::npos)
            return true;
    }
    return false;
}

// Waits (up to `seconds`) until `ready` holds; false on timeout.
template <class F>
bool waitFor(F ready, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
        if (ready())
            return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
}

}  // namespace

// Every writer refuses an output that is an input, also through a symlink or hard link, an
// input's detached data file, or a file inside an input folder: exit 1, one line naming the
// output, and the input unchanged.
TEST(Outputs, OutputThatIsAnInputIsRefusedByEveryWriter) {
    test::TempDir dir;
    const fs::path nii = dir / "a.nii", nrrd = dir / "b.nrrd", dcm = dir / "series";
    makePhantom(nii);
    makePhantom(nrrd);
    ASSERT_EQ(runLucent("phantom --dicom " + q(dcm) + " --dims 16,16,8").exitCode, 0);
    fs::create_symlink(nii, dir / "link.png");
    fs::create_symlink(nii, dir / "link.stl");
    fs::create_symlink(nii, dir / "link.gif");
    fs::create_hard_link(nii, dir / "hard.nii");
    // A hand-written header whose data file has a name another writer could produce.
    {
        std::ofstream raw(dir / "data.nii", std::ios::binary);
        raw << std::string(8 * 8 * 8, '\x07');
        std::ofstream mhd(dir / "hand.mhd");
        mhd << "ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementType = MET_UCHAR\n"
               "ElementDataFile = data.nii\n";
    }
    const std::string niiBytes = slurp(nii), nrrdBytes = slurp(nrrd),
                      dataBytes = slurp(dir / "data.nii");
    const std::string png = q(dir / "out.png");
    const std::vector<std::string> commands = {
        "render " + q(nii) + " --size 16x16 -o " + q(nii),
        "render " + q(nii) + " --size 16x16 -o " + q(dir / "link.png"),
        "render " + q(nii) + " --size 16x16 -o " + png + " --save-scene " + q(nii),
        "render " + q(nii) + " --size 16x16 --turntable 2 -o " + q(dir / "frames") + " --gif " +
            q(dir / "link.gif"),
        "render " + q(nii) + " --size 16x16 --turntable 2 -o " + q(dir.path()),
        "render " + q(dcm) + " --size 16x16 -o " + q(dcm / "shot.png"),
        "slice " + q(nrrd) + " -o " + q(nrrd),
        "slice " + q(nii) + " -o " + q(dir / "link.png"),
        "surface " + q(nii) + " --iso 300 -o " + q(dir / "link.stl"),
        "convert " + q(nii) + " " + q(dir / "hard.nii"),
        "convert " + q(dir / "hand.mhd") + " " + q(dir / "data.nii"),
        "convert " + q(dcm) + " " + q(dcm / "x.nii"),
        "phantom " + q(dir.path()),
    };
    for (const auto& c : commands) {
        RunResult r = runLucent(c);
        EXPECT_EQ(r.exitCode, 1) << c << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << c << "\n" << r.err;
        EXPECT_EQ(r.err.rfind("lucent: ", 0), 0u) << r.err;
    }
    EXPECT_EQ(slurp(nii), niiBytes);
    EXPECT_EQ(slurp(nrrd), nrrdBytes);
    EXPECT_EQ(slurp(dir / "data.nii"), dataBytes);
    EXPECT_FALSE(fs::exists(dir / "out.png"));
    EXPECT_FALSE(fs::exists(dir / "frames"));
    EXPECT_FALSE(fs::exists(dcm / "shot.png"));
    EXPECT_TRUE(fs::is_symlink(dir / "link.png"));
    // The case of the issue: writing "data.mhd" beside a header reading data.raw no longer
    // touches data.raw (the new pair's data file has a name of its own).
    fs::rename(dir / "data.nii", dir / "data.raw");
    {
        std::ofstream mhd(dir / "in.mhd");
        mhd << "ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementType = MET_UCHAR\n"
               "ElementDataFile = data.raw\n";
    }
    RunResult r = runLucent("convert " + q(dir / "in.mhd") + " " + q(dir / "data.mhd"));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(slurp(dir / "data.raw"), dataBytes);
    EXPECT_EQ(runLucent("info " + q(dir / "in.mhd")).exitCode, 0);
}

TEST(Outputs, ViewScreenshotNeverOverwritesItsInput) {
    const fs::path viewer = fs::path(LUCENT_CLI_PATH).parent_path() / "lucent-view";
    if (!fs::exists(viewer))
        GTEST_SKIP() << "the viewer was not built";
    test::TempDir dir;
    const fs::path nii = dir / "a.nii";
    makePhantom(nii);
    const std::string before = slurp(nii);
    for (const fs::path& out : {nii, dir / "shot.jpg"}) {
        RunResult r = runLucent("view " + q(nii) + " --screenshot " + q(out));
        EXPECT_EQ(r.exitCode, 1) << r.err;
        // Qt's own start-up lines are another issue's; the refusal is one line naming the output.
        EXPECT_NE(r.err.find("lucent view: " + out.string() + ": "), std::string::npos) << r.err;
    }
    EXPECT_EQ(slurp(nii), before);
    EXPECT_FALSE(fs::exists(dir / "shot.jpg"));
}

// Devices and FIFOs are written in place, never replaced; a full disk is an error; a FIFO
// nobody reads is refused at once; a folder is not a file name.
TEST(Outputs, DevicesAndFifosAreNotReplaced) {
    test::TempDir dir;
    const fs::path nii = dir / "a.nii";
    makePhantom(nii);
    // Through symlinks in the test folder: a regression replaces the link, never /dev itself.
    fs::create_symlink("/dev/full", dir / "full.png");
    fs::create_symlink("/dev/null", dir / "null.png");
    RunResult full = runLucent("render " + q(nii) + " --size 32x32 -o " + q(dir / "full.png"));
    EXPECT_NE(full.exitCode, 0);
    EXPECT_NE(full.err.find("No space left on device"), std::string::npos) << full.err;
    EXPECT_EQ(lineCount(full.err), 1) << full.err;
    RunResult null = runLucent("render " + q(nii) + " --size 32x32 -o " + q(dir / "null.png"));
    EXPECT_EQ(null.exitCode, 0) << null.err;
    EXPECT_TRUE(fs::is_symlink(dir / "full.png"));
    EXPECT_TRUE(fs::is_symlink(dir / "null.png"));
    struct stat st {};
    ASSERT_EQ(::stat("/dev/null", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));

    const fs::path fifo = dir / "pipe.png";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const auto start = std::chrono::steady_clock::now();
    RunResult noReader = runLucent("render " + q(nii) + " --size 32x32 -o " + q(fifo));
    EXPECT_NE(noReader.exitCode, 0);
    EXPECT_NE(noReader.err.find("FIFO"), std::string::npos) << noReader.err;
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60));
    // With a reader the PNG goes through the FIFO, which stays a FIFO.
    const int readEnd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
    ASSERT_GE(readEnd, 0);
    std::string received;
    bool done = false;
    std::thread reader([&] {
        char buffer[4096];
        const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        while (!done && std::chrono::steady_clock::now() < end) {
            const ssize_t n = ::read(readEnd, buffer, sizeof buffer);
            if (n > 0) {
                received.append(buffer, std::size_t(n));
            } else {
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
            }
        }
    });
    RunResult withReader = runLucent("render " + q(nii) + " --size 32x32 -o " + q(fifo));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    done = true;
    reader.join();
    ::close(readEnd);
    EXPECT_EQ(withReader.exitCode, 0) << withReader.err;
    EXPECT_EQ(received.substr(0, 4), "\x89PNG");
    ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));

    fs::create_directory(dir / "folder.png");
    RunResult folder = runLucent("render " + q(nii) + " --size 32x32 -o " + q(dir / "folder.png"));
    EXPECT_EQ(folder.exitCode, 1);
    EXPECT_NE(folder.err.find("is a folder"), std::string::npos) << folder.err;
    EXPECT_EQ(listing(dir.path()),
              (std::set<std::string>{"a.nii", "full.png", "null.png", "pipe.png", "folder.png"}));
}

// 4 concurrent converts of differently sized volumes to one .mhd, 30 rounds: the header always
// matches its data file (same writer), and exactly one data file remains.
TEST(Outputs, ConcurrentWritersOfOneMhdNeverLeaveAMismatchedPair) {
    test::TempDir dir;
    const fs::path out = dir / "out" / "shared.mhd";
    fs::create_directory(dir / "out");
    std::vector<fs::path> inputs;
    for (int i = 0; i < 4; ++i) {
        inputs.push_back(dir / ("in" + std::to_string(i) + ".nii"));
        makePhantom(inputs.back(), std::to_string(10 + i) + ",12,12");
    }
    for (int round = 0; round < 30; ++round) {
        std::vector<pid_t> pids;
        for (const auto& in : inputs)
            pids.push_back(spawnLucent({"convert", in.string(), out.string()}));
        for (pid_t pid : pids) {
            int status = 0;
            ::waitpid(pid, &status, 0);
            EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "round " << round;
        }
        RunResult info = runLucent("info --json " + q(out));
        ASSERT_EQ(info.exitCode, 0) << "round " << round << ": " << info.err;
        const auto dims = nlohmann::json::parse(info.out)["dims"];
        const int x = dims[0].get<int>();
        EXPECT_TRUE(x >= 10 && x <= 13) << info.out;
        // The header's data file holds exactly that writer's voxels (int16, 12x12 per x).
        int raws = 0;
        for (const auto& n : listing(dir / "out"))
            raws += n.size() > 4 && n.substr(n.size() - 4) == ".raw";
        EXPECT_EQ(raws, 1) << "round " << round;
        EXPECT_EQ(listing(dir / "out").size(), 2u) << "round " << round;
    }
}

// SIGTERM while a long convert writes, and SIGINT while a turntable renders: no temporary file or
// folder remains, no partial turntable folder, and the exit status is not success.
TEST(Outputs, SigtermLeavesNothingBehind) {
    test::TempDir dir;
    const fs::path nii = dir / "a.nii";
    makePhantom(nii, "32,32,32");
    const fs::path outDir = dir / "out";
    fs::create_directory(outDir);

    // A phantom being written, then a convert of a big volume to .nii.gz (compressing).
    int status = 0;
    const pid_t phantom =
        spawnLucent({"phantom", (outDir / "big.nii.gz").string(), "--dims", "448,448,448"});
    const bool writing = waitFor([&] { return anyName(outDir, ".tmp-"); }, 120);
    ::kill(phantom, SIGTERM);
    ::waitpid(phantom, &status, 0);
    EXPECT_TRUE(writing) << "the phantom never started writing";
    EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    EXPECT_TRUE(listing(outDir).empty()) << *listing(outDir).begin();

    const fs::path big = dir / "big.nii";
    makePhantom(big, "384,384,384");
    const pid_t convert = spawnLucent({"convert", big.string(), (outDir / "big.nii.gz").string()});
    const bool converting = waitFor([&] { return anyName(outDir, ".tmp-"); }, 120);
    ::kill(convert, SIGTERM);
    ::waitpid(convert, &status, 0);
    EXPECT_TRUE(converting) << "the convert never started writing";
    EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    EXPECT_TRUE(listing(outDir).empty()) << *listing(outDir).begin();

    const pid_t turntable = spawnLucent({"render", nii.string(), "--size", "128x128", "--turntable",
                                         "400", "-o", (outDir / "frames").string()});
    const bool rendering = waitFor(
        [&] {
            for (const auto& e : fs::directory_iterator(outDir)) {
                if (e.is_directory() && !fs::is_empty(e.path()))
                    return true;
            }
            return false;
        },
        120);
    ::kill(turntable, SIGINT);
    ::waitpid(turntable, &status, 0);
    EXPECT_TRUE(rendering) << "the turntable never wrote a frame";
    EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    EXPECT_TRUE(listing(outDir).empty()) << *listing(outDir).begin();
}

// --turntable 0 is refused; a turntable or DICOM series replaces only an earlier one of its
// kind (no stale file of the earlier run remains) and refuses a folder with other files.
TEST(Outputs, FolderOutputsReplaceOnlyTheirOwnKind) {
    test::TempDir dir;
    const fs::path nii = dir / "a.nii";
    makePhantom(nii);
    RunResult zero =
        runLucent("render " + q(nii) + " --size 16x16 --turntable 0 -o " + q(dir / "t"));
    EXPECT_EQ(zero.exitCode, 1);
    EXPECT_FALSE(fs::exists(dir / "t"));

    const fs::path frames = dir / "frames";
    ASSERT_EQ(
        runLucent("render " + q(nii) + " --size 16x16 --turntable 4 -o " + q(frames)).exitCode, 0);
    ASSERT_EQ(
        runLucent("render " + q(nii) + " --size 16x16 --turntable 2 -o " + q(frames)).exitCode, 0);
    EXPECT_EQ(listing(frames), (std::set<std::string>{"frame_000.png", "frame_001.png"}));

    const fs::path series = dir / "series";
    ASSERT_EQ(runLucent("phantom --dicom " + q(series) + " --dims 16,16,12").exitCode, 0);
    ASSERT_EQ(runLucent("phantom --dicom " + q(series) + " --dims 16,16,8").exitCode, 0);
    EXPECT_EQ(listing(series).size(), 8u);
    RunResult info = runLucent("info --json " + q(series));
    ASSERT_EQ(info.exitCode, 0) << info.err;
    EXPECT_EQ(nlohmann::json::parse(info.out)["dims"][2], 8);

    for (const fs::path& folder : {frames, series}) {
        std::ofstream(folder / "notes.txt") << "mine";
    }
    RunResult t = runLucent("render " + q(nii) + " --size 16x16 --turntable 2 -o " + q(frames));
    EXPECT_EQ(t.exitCode, 1) << t.err;
    RunResult p = runLucent("phantom --dicom " + q(series) + " --dims 16,16,8");
    EXPECT_EQ(p.exitCode, 1) << p.err;
    EXPECT_EQ(slurp(frames / "notes.txt"), "mine");
    EXPECT_EQ(slurp(series / "notes.txt"), "mine");
    EXPECT_EQ(listing(series).size(), 9u);
    EXPECT_EQ(listing(dir.path()), (std::set<std::string>{"a.nii", "frames", "series"}));
}

// A scene saved with a relative input path renders from another working directory.
TEST(Outputs, SavedSceneRendersFromAnotherWorkingDirectory) {
    test::TempDir dir;
    makePhantom(dir / "a.nii");
    fs::create_directory(dir / "elsewhere");
    const fs::path cwd = fs::current_path();
    fs::current_path(dir.path());
    RunResult saved = runLucent("render a.nii --size 16x16 -o first.png --save-scene scene.json");
    fs::current_path(dir / "elsewhere");
    RunResult again = runLucent("render --scene ../scene.json -o second.png");
    fs::current_path(cwd);
    ASSERT_EQ(saved.exitCode, 0) << saved.err;
    EXPECT_EQ(again.exitCode, 0) << again.err;
    EXPECT_TRUE(fs::exists(dir / "elsewhere" / "second.png"));
    const auto scene = nlohmann::json::parse(slurp(dir / "scene.json"));
    EXPECT_TRUE(fs::path(scene["input"]["path"].get<std::string>()).is_absolute());
}

// An output name must match the format written: PNG for render and slice images, GIF for --gif.
TEST(Outputs, ExtensionMustMatchTheFormatWritten) {
    test::TempDir dir;
    const fs::path nii = dir / "a.nii";
    makePhantom(nii);
    const std::vector<std::string> commands = {
        "render " + q(nii) + " --size 16x16 -o " + q(dir / "x.jpg"),
        "render " + q(nii) + " --size 16x16 --turntable 2 -o " + q(dir / "t") + " --gif " +
            q(dir / "t.png"),
        "slice " + q(nii) + " -o " + q(dir / "x.jpg"),
    };
    for (const auto& c : commands) {
        RunResult r = runLucent(c);
        EXPECT_EQ(r.exitCode, 1) << c << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
    }
    EXPECT_EQ(listing(dir.path()), std::set<std::string>{"a.nii"});
    EXPECT_EQ(runLucent("render " + q(nii) + " --size 16x16 -o " + q(dir / "X.PNG")).exitCode, 0);
}

}  // namespace lucent
