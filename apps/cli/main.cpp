// `lucent`: the command-line front end. Every subcommand lives in its own file and calls the
// library; this file only wires them together.
#include <csignal>
#include <cstdio>
#include <exception>
#include <lucent/io/temporaries.h>
#include <new>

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

}  // namespace

int main(int argc, char** argv) {
    using namespace lucent::cli;
    installSignalHandlers();
    CLI::App app{"Lucent: medical volume rendering (DICOM, NIfTI, NRRD, MetaImage, image stacks, raw)"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "lucent 0.1.0");
    registerInfo(app);
    registerConvert(app);
    registerPhantom(app);
    registerRender(app);
    registerSlice(app);
    registerSurface(app);
    registerPresets(app);
    registerBench(app);
    registerView(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 1;  // usage errors exit 1 (DESIGN.md contract)
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "lucent: out of memory (try --max-memory or a smaller input)\n");
        return 4;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lucent: internal error: %s\n", e.what());
        return 4;
    }
    return exitCode();
}
