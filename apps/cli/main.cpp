// `lucent`: the command-line front end. Every subcommand lives in its own file and calls the
// library; this file only wires them together.
#include <cstdio>
#include <exception>
#include <new>

#include "cli_common.h"

int main(int argc, char** argv) {
    using namespace lucent::cli;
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
