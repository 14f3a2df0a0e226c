#include "cinematic_cli.h"

#include <cmath>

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
    cmd.add_option("--exposure", c.exposure, "Radiance scale before tone mapping (default 1)")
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
}

Result<cinematic::CinematicSettings> cinematicSettings(const CinematicCli& c) {
    cinematic::CinematicSettings s;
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
    auto positive = [](double v, const char* flag) -> Result<void> {
        if (!(v > 0) || !std::isfinite(v))
            return usage(std::string(flag) + " must be a positive number");
        return {};
    };
    LUCENT_TRY(positive(c.exposure, "--exposure"));
    LUCENT_TRY(positive(c.densityScale, "--density-scale"));
    if (!(c.environmentIntensity >= 0) || !std::isfinite(c.environmentIntensity))
        return usage("--environment-intensity must be a number >= 0");
    if (!(c.surfaceGradient >= 0) || !std::isfinite(c.surfaceGradient))
        return usage("--surface-gradient must be a number >= 0 (0 = automatic)");
    s.samplesPerPixel = c.spp;
    s.bounces = c.bounces;
    s.seed = std::uint32_t(c.seed);
    s.timeBudgetSeconds = c.timeBudget;
    s.exposure = c.exposure;
    s.anisotropy = c.anisotropy;
    s.densityScale = c.densityScale;
    s.surfaceGradient = c.surfaceGradient;
    s.showEnvironment = c.showEnvironment;
    if (!c.environment.empty()) {
        LUCENT_ASSIGN_OR_RETURN(s.environment, cinematic::loadEnvironmentPfm(c.environment));
    }
    s.environment.intensity = c.environmentIntensity;
    if (c.keyLight == "none") {
        s.keyLights.clear();
    } else if (!c.keyLight.empty()) {
        LUCENT_ASSIGN_OR_RETURN(const auto v, parseNumberList(c.keyLight, "--key-light"));
        if (v.size() < 3 || v.size() > 5)
            return usage("--key-light expects x,y,z[,intensity[,radius_deg]] or 'none'");
        cinematic::KeyLight light;
        light.directionCamera = {v[0], v[1], v[2]};
        if (!(length(light.directionCamera) > 0))
            return usage("--key-light direction must not be zero");
        if (v.size() > 3)
            light.intensity = v[3];
        if (v.size() > 4)
            light.angularRadiusDeg = v[4];
        if (!(light.intensity >= 0) ||
            !(light.angularRadiusDeg >= 0 && light.angularRadiusDeg <= 90))
            return usage("--key-light intensity must be >= 0 and its radius 0..90 degrees");
        s.keyLights = {light};
    }
    return s;
}

}  // namespace lucent::cli
