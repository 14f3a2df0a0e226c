// libFuzzer target for the `lucent` command line: the input, split on NUL bytes, is the
// argument vector, parsed and run by the real subcommands (lucent_cli_core) that read an
// input: info, convert, render, slice, surface (and presets). Everything up to loading runs:
// CLI11 parsing, option checks, scene and transfer-function files, toReadOptions, output
// naming, io::open's choice of reader.
//
// The process works in an empty folder and skips argument vectors with an absolute path or
// "..", so every path names nothing: loading fails before any heavy work and nothing outside
// the folder is read or written. phantom, bench and view (which write, compute or exec
// without an input) are not registered. Checked: no crash or leak, only CLI11's parse errors
// escape as exceptions (main() would report any other as an internal error, exit 4), the exit
// code is 0..4, and the folder is still empty afterwards (a failed command leaves no file).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_common.h"
#include "fuzz_detached_reader.h"

namespace {

const std::filesystem::path& sandbox() {
    static const lucent::fuzz::EmptyDir dir("lucent-fuzz-cli-");
    static const bool entered = [] {
        std::error_code ec;
        std::filesystem::current_path(dir.path, ec);
        if (ec)
            std::abort();
        return true;
    }();
    (void)entered;
    return dir.path;
}

// Arguments that could name a file outside the sandbox.
bool escapes(const std::string& arg) {
    return (!arg.empty() && (arg.front() == '/' || arg.front() == '~')) ||
           arg.find("..") != std::string::npos;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace lucent::cli;
    const auto& dir = sandbox();
    std::vector<std::string> args{"lucent"};
    std::string arg;
    for (std::size_t i = 0; i < size; ++i) {
        if (data[i] == 0) {
            args.push_back(arg);
            arg.clear();
        } else {
            arg.push_back(char(data[i]));
        }
    }
    if (size > 0)
        args.push_back(arg);
    if (args.size() > 64)
        return 0;
    for (const auto& a : args) {
        if (escapes(a))
            return 0;
    }

    CLI::App app{"lucent"};
    app.require_subcommand(1);
    registerInfo(app);
    registerConvert(app);
    registerRender(app);
    registerSlice(app);
    registerSurface(app);
    registerPresets(app);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    exitCode() = 0;
    try {
        app.parse(int(argv.size()), argv.data());
    } catch (const CLI::ParseError&) {
        exitCode() = 1;
    }
    if (exitCode() < 0 || exitCode() > 4)
        std::abort();

    std::error_code ec;
    if (!std::filesystem::is_empty(dir, ec) || ec) {
        for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
            std::filesystem::remove_all(entry, ec);
        std::abort();  // a command that could load nothing wrote a file
    }
    return 0;
}
