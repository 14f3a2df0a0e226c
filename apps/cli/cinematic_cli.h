// `lucent render --mode cinematic`: the path tracer's flags (--spp, --bounces, --seed,
// --time-budget, --exposure, --anisotropy, --density-scale, --surface-gradient,
// --environment, --key-light, --show-environment, --filter-noise) and their checks.
#pragma once

#include <lucent/cinematic/cinematic.h>
#include <lucent/scene/scene_file.h>

#include <CLI/CLI.hpp>
#include <string>

namespace lucent::cli {

inline constexpr const char* kCinematicMode = "cinematic";

struct CinematicCli {
    int spp = 16, bounces = 3;
    long long seed = 0;
    double timeBudget = 0, exposure = 1.5, anisotropy = 0, densityScale = 1, surfaceGradient = 0,
           environmentIntensity = 0.6;
    std::string environment, keyLight;
    bool showEnvironment = false, filterNoise = false;
};

void addCinematicFlags(CLI::App& cmd, CinematicCli& c);

// The first of those flags given on the command line, or nullptr: they mean nothing without
// --mode cinematic, so the caller refuses them rather than ignore them.
const char* givenCinematicFlag(const CLI::App* cmd);

// The flags over `layer` (a --scene file's, or the defaults): with fromScene only the flags
// given, otherwise all. Each bad value is refused naming its flag (InvalidArgument).
Result<void> applyCinematicFlags(const CLI::App* cmd,
                                 const CinematicCli& c,
                                 bool fromScene,
                                 scene::CinematicLayer& layer);

// The settings to render with: the layer's, with its environment image read (errors name
// the file).
Result<cinematic::CinematicSettings> cinematicSettings(const scene::CinematicLayer& layer);

}  // namespace lucent::cli
