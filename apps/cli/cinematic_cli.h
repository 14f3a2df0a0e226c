// `lucent render --mode cinematic`: the path tracer's flags (--spp, --bounces, --seed,
// --time-budget, --exposure, --anisotropy, --density-scale, --surface-gradient,
// --environment, --key-light, --show-environment), their checks, and one frame rendered.
#pragma once

#include <lucent/cinematic/cinematic.h>
#include <lucent/render/render_options.h>

#include <CLI/CLI.hpp>
#include <string>

namespace lucent::cli {

inline constexpr const char* kCinematicMode = "cinematic";

struct CinematicCli {
    int spp = 16, bounces = 3;
    long long seed = 0;
    double timeBudget = 0, exposure = 1, anisotropy = 0, densityScale = 1, surfaceGradient = 0,
           environmentIntensity = 0.6;
    std::string environment, keyLight;
    bool showEnvironment = false;
};

void addCinematicFlags(CLI::App& cmd, CinematicCli& c);

// The settings the flags ask for, each bad value refused naming its flag (InvalidArgument);
// the --environment image is read here (errors name the file).
Result<cinematic::CinematicSettings> cinematicSettings(const CinematicCli& c);

}  // namespace lucent::cli
