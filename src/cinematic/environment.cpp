// The environment's radiance, its PFM loader, and the tone mapper.
#include "environment.h"

#include <lucent/transfer/appearance.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "scattering.h"

namespace lucent::cinematic {

std::array<double, 3> environmentRadiance(const Environment& env, const Vec3d& dirCamera) {
    std::array<double, 3> out{};
    if (!env.rgb.empty()) {
        // Longitude about the camera's up axis (y), latitude from it.
        const double lon = std::atan2(dirCamera.x, -dirCamera.z);  // 0: straight ahead
        const double lat = std::acos(std::clamp(dirCamera.y, -1.0, 1.0));
        const auto x = std::clamp(int((lon / (2 * kPi) + 0.5) * env.width), 0, env.width - 1);
        const auto y = std::clamp(int(lat / kPi * env.height), 0, env.height - 1);
        const float* p = &env.rgb[3 * (std::size_t(y) * std::size_t(env.width) + std::size_t(x))];
        for (int c = 0; c < 3; ++c) out[std::size_t(c)] = double(p[c]) * env.intensity;
        return out;
    }
    // Sky above the horizon, ground below, blended over a band of +-0.2 in height.
    const double h = dirCamera.y;
    for (std::size_t c = 0; c < 3; ++c) {
        const double up = std::clamp(h / 0.8, 0.0, 1.0), down = std::clamp(-h / 0.2, 0.0, 1.0);
        const double mid = env.horizon[c];
        out[c] = env.intensity * (h >= 0 ? mid + (env.sky[c] - mid) * std::sqrt(up)
                                         : mid + (env.ground[c] - mid) * down);
    }
    return out;
}

Result<Environment> loadEnvironmentPfm(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        return makeError(ErrorCode::NotFound, path.string() + ": no such environment image");
    if (!std::filesystem::is_regular_file(path, ec))
        return makeError(ErrorCode::InvalidFormat,
                         path.string() + ": the environment image must be a regular file (a PFM)");
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return makeError(ErrorCode::Io, path.string() + ": cannot open the environment image");
    auto bad = [&](const std::string& why) {
        return makeError(ErrorCode::InvalidFormat, path.string() + ": " + why);
    };
    auto truncated = [&] {
        return makeError(ErrorCode::Truncated, path.string() + ": PFM pixels cut short");
    };
    std::string magic;
    long long width = 0, height = 0;
    double scale = 0;
    if (!(in >> magic >> width >> height >> scale) || magic != "PF")
        return bad("not a colour PFM (expected 'PF', width, height, scale)");
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
        return bad("PFM size must be 1..16384 a side");
    if (!std::isfinite(scale) || scale == 0)
        return bad("PFM scale must be a non-zero number");
    in.get();  // the single whitespace byte before the pixels
    Environment env;
    env.width = int(width);
    env.height = int(height);
    env.rgb.resize(3 * std::size_t(width) * std::size_t(height));
    const bool littleEndian = scale < 0;
    // PFM rows run bottom to top; ours top to bottom.
    std::vector<float> row(3 * std::size_t(width));
    for (long long y = height - 1; y >= 0; --y) {
        if (!in.read(reinterpret_cast<char*>(row.data()), std::streamsize(row.size() * 4)))
            return truncated();
        for (auto& v : row) {
            std::uint32_t bits;
            std::memcpy(&bits, &v, 4);
            if (littleEndian != (std::endian::native == std::endian::little))
                bits = __builtin_bswap32(bits);
            std::memcpy(&v, &bits, 4);
            if (!std::isfinite(v) || v < 0)
                return bad("PFM pixels must be finite and non-negative");
        }
        std::copy(row.begin(), row.end(), env.rgb.begin() + std::ptrdiff_t(3 * width * y));
    }
    return env;
}

std::array<double, 3> filmic(const std::array<double, 3>& linear) {
    // Narkowicz's fit of the ACES reference rendering transform: a soft toe and shoulder.
    std::array<double, 3> out{};
    for (std::size_t c = 0; c < 3; ++c) {
        const double x = std::max(0.0, linear[c]);
        out[c] = std::clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
    }
    return out;
}

std::array<std::uint8_t, 3> toneMap(const std::array<float, 3>& radiance, double exposure) {
    const auto d = filmic({radiance[0] * exposure, radiance[1] * exposure, radiance[2] * exposure});
    return {transfer::linearToSrgbByte(d[0]), transfer::linearToSrgbByte(d[1]),
            transfer::linearToSrgbByte(d[2])};
}

}  // namespace lucent::cinematic
