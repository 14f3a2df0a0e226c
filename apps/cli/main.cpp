// `lucent`: the command-line front end. Every subcommand lives in its own file and calls the
// library; this file only wires them together.
#include <lucent/core/version.h>
#include <lucent/io/temporaries.h>

#include <csignal>
#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include "cli_common.h"

namespace {

// SIGINT/SIGTERM/SIGHUP: remove the temporaries of writes in progress (async-signal-safe),
// then die of the signal as the default action would, so the exit status still says so.
extern "C" void removeTemporariesAndDie(int signal) {
    lucent::io::removeTemporaries();
    std::signal(signal, SIG_DFL);
    std::raise(signal);
}

void installSignalHandlers() {
    struct sigaction action {};
    action.sa_handler = removeTemporariesAndDie;
    sigemptyset(&action.sa_mask);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&action.sa_mask, s);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &action, nullptr);
    // A FIFO output whose reader goes away: write() then fails with EPIPE and the error (with
    // the temporaries' clean-up) takes its normal path instead of a silent death.
    std::signal(SIGPIPE, SIG_IGN);
}

// The subcommand a parse error belongs to, for "(see lucent <sub> --help)": the one CLI11 had
// reached, else the first argument that names one.
std::string subcommandOf(const CLI::App& app, int argc, char** argv) {
    const auto parsed = app.get_subcommands();
    if (!parsed.empty())
        return parsed.front()->get_name();
    for (int i = 1; i < argc; ++i) {
        for (const CLI::App* sub : app.get_subcommands(std::function<bool(const CLI::App*)>{})) {
            if (sub->get_name() == argv[i])
                return sub->get_name();
        }
    }
    return "";
}

// One line, the same shape as every other error (CLI11's own output takes two).
int reportParseError(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
    const std::string sub = subcommandOf(app, argc, argv);
    std::fprintf(stderr, "lucent: %s (see lucent %s%s--help)\n", e.what(), sub.c_str(),
                 sub.empty() ? "" : " ");
    return 1;  // usage errors exit 1 (DESIGN.md contract)
}

}  // namespace

int main(int argc, char** argv) {
    using namespace lucent::cli;
    installSignalHandlers();
    CLI::App app{
        "Lucent: medical volume rendering (DICOM, NIfTI, NRRD, MetaImage, image stacks, raw)"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("lucent ") + lucent::kVersion);
    app.add_flag("--verbose", verbose(),
                 "Also show the libraries' own messages (codecs, GDCM) on stderr");
    registerInfo(app);
    registerConvert(app);
    registerPhantom(app);
    registerRender(app);
    registerSlice(app);
    registerSurface(app);
    registerPresets(app);
    registerBench(app);
    registerView(app);
    registerStats(app);
    registerCenterline(app);
    registerReconstruct(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {
        return app.exit(e);  // --help, --version: CLI11 prints them as they are
    } catch (const CLI::ParseError& e) {
        return reportParseError(app, e, argc, argv);
    } catch (const std::bad_alloc&) {
        const std::string& input = currentInput();
        std::fprintf(stderr, "lucent: %s%sout of memory (try --max-memory or a smaller input)\n",
                     input.c_str(), input.empty() ? "" : ": ");
        return 4;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lucent: internal error: %s\n", e.what());
        return 4;
    }
    return exitCode();
}
