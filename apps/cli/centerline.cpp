// `lucent centerline INPUT --from X,Y,Z --to X,Y,Z [--threshold HU] -o PATH.json`: a path
// through a lumen (airway, sinus, colon) for `render --endoscopy --fly` and `slice --curve`.
#include <lucent/endoscopy/centerline.h>
#include <lucent/io/file_util.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli_common.h"

namespace lucent::cli {

namespace {

struct CenterlineCommand {
    InputOptions input;
    std::string from, to, output;
    double threshold = -400;
    double spacingMm = 1;
};

Result<void> writePath(const std::vector<Vec3d>& points, const std::string& path) {
    nlohmann::json list = nlohmann::json::array();
    for (const Vec3d& p : points) list.push_back({p.x, p.y, p.z});
    const std::string text = nlohmann::json{{"points", list}}.dump(1) + "\n";
    return io::writeFileAtomically(path, std::as_bytes(std::span(text.data(), text.size())));
}

Result<double> runCenterline(const CenterlineCommand& c) {
    if (!c.output.ends_with(".json")) {
        return makeError(ErrorCode::InvalidArgument, "-o must name a .json file", c.output);
    }
    LUCENT_ASSIGN_OR_RETURN(const Vec3d from, parseTriple(c.from, "--from"));
    LUCENT_ASSIGN_OR_RETURN(const Vec3d to, parseTriple(c.to, "--to"));
    LUCENT_TRY(checkOutputs({c.input.input}, {{c.output}}));
    LUCENT_ASSIGN_OR_RETURN(const Volume volume, loadInput(c.input));
    endoscopy::CenterlineOptions options;
    options.threshold = c.threshold;
    options.spacingMm = c.spacingMm;
    options.threads = c.input.threads;
    options.maxBytes = std::uint64_t(c.input.maxMemoryMb * 1024.0 * 1024.0);
    ProgressBar bar("centre line");
    options.progress = bar.callback();
    LUCENT_ASSIGN_OR_RETURN(const auto points,
                            endoscopy::findCenterline(volume, from, to, options));
    LUCENT_TRY(writePath(points, c.output));
    double lengthMm = 0;
    for (std::size_t i = 1; i < points.size(); ++i) lengthMm += length(points[i] - points[i - 1]);
    std::printf("wrote %s: %zu points, %.1f mm through the lumen below %g\n", c.output.c_str(),
                points.size(), lengthMm, c.threshold);
    return lengthMm;
}

}  // namespace

void registerCenterline(CLI::App& app) {
    auto c = std::make_shared<CenterlineCommand>();
    auto* cmd = app.add_subcommand(
        "centerline",
        "A path through a lumen (airway, sinus, colon) between two points, kept to its middle: "
        "{\"points\": [[x, y, z], ...]} in LPS mm, for render --endoscopy --fly and slice --curve");
    addInputOptions(*cmd, c->input);
    cmd->add_option("--from", c->from, "Start point X,Y,Z (LPS mm), in or within 5 mm of the lumen")
        ->required();
    cmd->add_option("--to", c->to, "End point X,Y,Z (LPS mm)")->required();
    cmd->add_option("--threshold", c->threshold,
                    "Values below it are lumen (HU for CT; default -400: air)")
        ->default_val(-400)
        ->check(CLI::Range(-1e9, 1e9));
    cmd->add_option("--point-spacing", c->spacingMm, "Spacing of the path's points in mm")
        ->default_val(1)
        ->check(CLI::Range(0.01, 100.0));
    cmd->add_option("-o,--output", c->output, "Output path .json")->required();
    cmd->callback([c] {
        auto done = runCenterline(*c);
        exitCode() = done ? 0 : reportError(done.error());
    });
}

}  // namespace lucent::cli
