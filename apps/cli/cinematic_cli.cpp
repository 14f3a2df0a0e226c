#include "cinematic_cli.h"

#include <cmath>
#include <filesystem>
#include <utility>
#include <vector>

#include "cli_common.h"
#include "render_flags.h"

namespace lucent::cli {

namespace {
Error usage(std::string message) {
    return makeError(ErrorCode::InvalidArgument, std::move(message));
}
}  // namespace

void addCinematicFlags(CLI::App& cmd, CinematicCli& c) {
    const char* group = "Cinematic (--mode cinematic)";
    cmd.add_option("--spp", c.spp, "Samples per pixel, 1..65536 (default 16)")->group(group);
    cmd.add_option("--bounces", c.bounces,
                   "Scattering events after the first, 0..64 (default 3; 0 = single scattering)")
        ->group(group);
    cmd.add_option("--seed", c.seed, "Seed of the random sequences, 0..4294967295 (default 0)")
        ->group(group);
    cmd.add_option("--time-budget", c.timeBudget,
                   "Stop after the pass that takes the render past S seconds (0 = no limit)")
        ->group(group);
    cmd.add_option("--exposure", c.exposure, "Radiance scale before tone mapping (default 1.5)")
        ->group(group);
    cmd.add_option("--anisotropy", c.anisotropy,
                   "Henyey-Greenstein g of volume scattering, -0.99..0.99 (default 0)")
        ->group(group);
    cmd.add_option("--density-scale", c.densityScale,
                   "Multiplies the extinction derived from the opacity (default 1)")
        ->group(group);
    cmd.add_option("--surface-gradient", c.surfaceGradient,
                   "Gradient (value units/mm) where a collision scatters like a surface with "
                   "probability 63% (default: a quarter of the visible value span)")
        ->group(group);
    cmd.add_option("--environment", c.environment,
                   "Equirectangular HDR environment as a colour PFM (default: a studio gradient)")
        ->group(group);
    cmd.add_option("--environment-intensity", c.environmentIntensity,
                   "Scale of the environment's radiance (default 0.6)")
        ->group(group);
    cmd.add_option("--key-light", c.keyLight,
                   "Key light x,y,z[,intensity[,radius_deg]] in the camera frame (x right, y up, "
                   "z towards the viewer), or 'none' (default -0.5,0.6,1,2.5,4)")
        ->group(group);
    cmd.add_flag("--show-environment", c.showEnvironment,
                 "Show the environment behind the volume instead of the background")
        ->group(group);
    cmd.add_flag("--filter-noise", c.filterNoise,
                 "Smooth the remaining noise with an edge-aware filter guided by depth and "
                 "normal (previews; biased, so not for reference images)")
        ->group(group);
}

const char* givenCinematicFlag(const CLI::App* cmd) {
    for (const char* flag :
         {"--spp", "--bounces", "--seed", "--time-budget", "--exposure", "--anisotropy",
          "--density-scale", "--surface-gradient", "--environment", "--environment-intensity",
          "--key-light", "--show-environment", "--filter-noise"}) {
        if (cmd->count(flag) > 0)
            return flag;
    }
    return nullptr;
}

namespace {

Result<void> checkCinematicFlags(const CinematicCli& c) {
    if (c.spp < 1 || c.spp > cinematic::kMaxSamplesPerPixel)
        return usage("--spp must be 1..65536");
    if (c.bounces < 0 || c.bounces > cinematic::kMaxBounces)
        return usage("--bounces must be 0..64");
    if (c.seed < 0 || c.seed > 4294967295LL)
        return usage("--seed must be 0..4294967295");
    if (!(c.timeBudget >= 0) || !std::isfinite(c.timeBudget))
        return usage("--time-budget must be a number of seconds >= 0");
    if (!(c.anisotropy >= -0.99 && c.anisotropy <= 0.99))
        return usage("--anisotropy must be in -0.99..0.99");
    for (auto [v, flag] :
         {std::pair{c.exposure, "--exposure"}, {c.densityScale, "--density-scale"}}) {
        if (!(v > 0) || !std::isfinite(v))
            return usage(std::string(flag) + " must be a positive number");
    }
    if (!(c.environmentIntensity >= 0) || !std::isfinite(c.environmentIntensity))
        return usage("--environment-intensity must be a number >= 0");
    if (!(c.surfaceGradient >= 0) || !std::isfinite(c.surfaceGradient))
        return usage("--surface-gradient must be a number >= 0 (0 = automatic)");
    return {};
}

Result<std::vector<cinematic::KeyLight>> parseKeyLight(const std::string& text) {
    if (text == "none")
        return std::vector<cinematic::KeyLight>{};
    LUCENT_ASSIGN_OR_RETURN(const auto v, parseNumberList(text, "--key-light"));
    if (v.size() < 3 || v.size() > 5)
        return usage("--key-light expects x,y,z[,intensity[,radius_deg]] or 'none'");
    cinematic::KeyLight light;
    light.directionCamera = {v[0], v[1], v[2]};
    if (!(length(light.directionCamera) > 0) || !std::isfinite(v[0] + v[1] + v[2]))
        return usage("--key-light direction must be finite and not zero");
    if (v.size() > 3)
        light.intensity = v[3];
    if (v.size() > 4)
        light.angularRadiusDeg = v[4];
    if (!(light.intensity >= 0) || !std::isfinite(light.intensity) ||
        !(light.angularRadiusDeg >= 0 && light.angularRadiusDeg <= 90))
        return usage("--key-light intensity must be >= 0 and its radius 0..90 degrees");
    return std::vector<cinematic::KeyLight>{light};
}

}  // namespace

Result<void> applyCinematicFlags(const CLI::App* cmd,
                                 const CinematicCli& c,
                                 bool fromScene,
                                 scene::CinematicLayer& layer) {
    LUCENT_TRY(checkCinematicFlags(c));
    auto use = [&](const char* flag) { return !fromScene || cmd->count(flag) > 0; };
    auto& s = layer.settings;
    if (use("--spp"))
        s.samplesPerPixel = c.spp;
    if (use("--bounces"))
        s.bounces = c.bounces;
    if (use("--seed"))
        s.seed = std::uint32_t(c.seed);
    if (use("--time-budget"))
        s.timeBudgetSeconds = c.timeBudget;
    if (use("--exposure"))
        s.exposure = c.exposure;
    if (use("--anisotropy"))
        s.anisotropy = c.anisotropy;
    if (use("--density-scale"))
        s.densityScale = c.densityScale;
    if (use("--surface-gradient"))
        s.surfaceGradient = c.surfaceGradient;
    if (use("--show-environment"))
        s.showEnvironment = c.showEnvironment;
    if (use("--filter-noise"))
        s.filterNoise = c.filterNoise;
    if (use("--environment-intensity"))
        s.environment.intensity = c.environmentIntensity;
    if (use("--environment"))  // absolute, so that a saved scene finds it from anywhere
        layer.environmentFile =
            c.environment.empty() ? "" : std::filesystem::absolute(c.environment).string();
    if (use("--key-light") && !c.keyLight.empty()) {
        LUCENT_ASSIGN_OR_RETURN(s.keyLights, parseKeyLight(c.keyLight));
    }
    return {};
}

Result<cinematic::CinematicSettings> cinematicSettings(const scene::CinematicLayer& layer) {
    cinematic::CinematicSettings s = layer.settings;
    if (!layer.environmentFile.empty()) {
        LUCENT_ASSIGN_OR_RETURN(auto image, cinematic::loadEnvironmentPfm(layer.environmentFile));
        s.environment.width = image.width;
        s.environment.height = image.height;
        s.environment.rgb = std::move(image.rgb);
    }
    LUCENT_TRY(cinematic::validate(s));
    return s;
}

}  // namespace lucent::cli
