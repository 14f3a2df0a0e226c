#include <lucent/volume/denoise.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <mutex>
#include <vector>

namespace lucent {

namespace {

// The volume's values as floats, the working copy every filter reads.
std::vector<float> toFloats(const Volume& v) {
    std::vector<float> out(std::size_t(v.voxelCount()));
    visitVoxels(v, [&](auto voxels) {
        for (std::size_t i = 0; i < out.size(); ++i) out[i] = float(voxels[i]);
    });
    return out;
}

// Runs slice(k, in, out) for every slice k, `passes` times (out of pass p is in of p + 1),
// reporting progress and stopping when asked.
template <class SliceFn>
Result<std::vector<float>> runPasses(const Volume& v,
                                     int passes,
                                     const DenoiseOptions& o,
                                     SliceFn&& slice) {
    std::vector<float> in = toFloats(v), out(in.size());
    const std::int64_t slices = v.dims().z;
    std::atomic<std::int64_t> done{0};
    std::atomic<bool> cancelled{false};
    std::mutex progressMutex;
    for (int p = 0; p < passes && !cancelled; ++p) {
        parallelFor(
            slices,
            [&](std::int64_t k) {
                if (cancelled)
                    return;
                slice(k, in, out);
                const double fraction = double(++done) / double(slices * passes);
                if (o.progress) {
                    std::lock_guard lock(progressMutex);
                    if (!cancelled && !o.progress(fraction))
                        cancelled = true;
                }
            },
            o.threads);
        std::swap(in, out);
    }
    if (cancelled)
        return makeError(ErrorCode::Cancelled, "denoising cancelled");
    return in;
}

// The noise's standard deviation, robustly: the median absolute difference of neighbours
// along x (1.4826 MAD / sqrt 2, which edges and the never-scanned zeros barely move), at
// least 1e-3 of the value range.
double estimateNoise(const std::vector<float>& v, std::int64_t nx, double span) {
    std::vector<float> diffs;
    diffs.reserve(v.size() / 3 + 1);
    for (std::size_t i = 0; i + 1 < v.size(); i += 3) {
        if ((std::int64_t(i) + 1) % nx == 0 || (v[i] == 0 && v[i + 1] == 0))
            continue;
        diffs.push_back(std::abs(v[i + 1] - v[i]));
    }
    if (diffs.empty())
        return 1e-3 * span;
    const auto mid = diffs.begin() + std::ptrdiff_t(diffs.size() / 2);
    std::nth_element(diffs.begin(), mid, diffs.end());
    return std::max(1e-3 * span, 1.4826 * double(*mid) / std::sqrt(2.0));
}

struct Grid {
    std::int64_t nx, ny, nz;
    std::size_t at(std::int64_t i, std::int64_t j, std::int64_t k) const {
        return std::size_t(i + nx * (j + ny * k));
    }
};

void medianSlice(
    const Grid& g, int r, std::int64_t k, const std::vector<float>& in, std::vector<float>& out) {
    std::vector<float> window;
    for (std::int64_t j = 0; j < g.ny; ++j) {
        for (std::int64_t i = 0; i < g.nx; ++i) {
            window.clear();
            for (std::int64_t z = std::max<std::int64_t>(0, k - r); z <= std::min(g.nz - 1, k + r);
                 ++z) {
                for (std::int64_t y = std::max<std::int64_t>(0, j - r);
                     y <= std::min(g.ny - 1, j + r); ++y) {
                    for (std::int64_t x = std::max<std::int64_t>(0, i - r);
                         x <= std::min(g.nx - 1, i + r); ++x)
                        window.push_back(in[g.at(x, y, z)]);
                }
            }
            const auto mid = window.begin() + std::ptrdiff_t(window.size() / 2);
            std::nth_element(window.begin(), mid, window.end());
            out[g.at(i, j, k)] = *mid;
        }
    }
}

// Spatial weights per offset and range weights from a table over the squared difference
// (cut at 4 range sigmas, where the weight is below 4e-4): no exp per sample.
class BilateralKernel {
public:
    BilateralKernel(double spatialSigma, double rangeSigma)
        : r_(int(std::ceil(2 * spatialSigma))), maxD2_(16 * rangeSigma * rangeSigma) {
        const int w = 2 * r_ + 1;
        spatial_.resize(std::size_t(w * w * w));
        for (int z = -r_; z <= r_; ++z) {
            for (int y = -r_; y <= r_; ++y) {
                for (int x = -r_; x <= r_; ++x)
                    spatial_[offset(x, y, z)] = float(std::exp(-double(x * x + y * y + z * z) /
                                                               (2 * spatialSigma * spatialSigma)));
            }
        }
        range_.resize(kTable + 1);
        for (int t = 0; t <= kTable; ++t)
            range_[std::size_t(t)] =
                float(std::exp(-maxD2_ * t / kTable / (2 * rangeSigma * rangeSigma)));
    }
    int radius() const { return r_; }
    float weight(int x, int y, int z, float d) const {
        const double d2 = double(d) * double(d);
        if (d2 >= maxD2_)
            return 0;
        return spatial_[offset(x, y, z)] * range_[std::size_t(d2 / maxD2_ * kTable)];
    }

private:
    static constexpr int kTable = 4096;
    std::size_t offset(int x, int y, int z) const {
        const int w = 2 * r_ + 1;
        return std::size_t((x + r_) + w * ((y + r_) + w * (z + r_)));
    }
    int r_;
    double maxD2_;
    std::vector<float> spatial_, range_;
};

void bilateralSlice(const Grid& g,
                    const BilateralKernel& kernel,
                    std::int64_t k,
                    const std::vector<float>& in,
                    std::vector<float>& out) {
    const int r = kernel.radius();
    for (std::int64_t j = 0; j < g.ny; ++j) {
        for (std::int64_t i = 0; i < g.nx; ++i) {
            const float centre = in[g.at(i, j, k)];
            float sum = 0, weights = 0;
            for (std::int64_t z = std::max<std::int64_t>(0, k - r); z <= std::min(g.nz - 1, k + r);
                 ++z) {
                for (std::int64_t y = std::max<std::int64_t>(0, j - r);
                     y <= std::min(g.ny - 1, j + r); ++y) {
                    for (std::int64_t x = std::max<std::int64_t>(0, i - r);
                         x <= std::min(g.nx - 1, i + r); ++x) {
                        const float v = in[g.at(x, y, z)];
                        const float w =
                            kernel.weight(int(x - i), int(y - j), int(z - k), v - centre);
                        sum += w * v;
                        weights += w;
                    }
                }
            }
            out[g.at(i, j, k)] = sum / weights;
        }
    }
}

// One explicit Perona-Malik step: flux to each of the 6 neighbours weighted by
// g(d) = 1 / (1 + (d / K)^2); zero flux across the volume's faces.
void diffusionSlice(const Grid& g,
                    double conductance,
                    std::int64_t k,
                    const std::vector<float>& in,
                    std::vector<float>& out) {
    constexpr double kStep = 1.0 / 7;
    const double invK2 = 1 / (conductance * conductance);
    for (std::int64_t j = 0; j < g.ny; ++j) {
        for (std::int64_t i = 0; i < g.nx; ++i) {
            const double c = in[g.at(i, j, k)];
            double flux = 0;
            const std::array<std::array<std::int64_t, 3>, 6> n{{{i - 1, j, k},
                                                                {i + 1, j, k},
                                                                {i, j - 1, k},
                                                                {i, j + 1, k},
                                                                {i, j, k - 1},
                                                                {i, j, k + 1}}};
            for (const auto& p : n) {
                if (p[0] < 0 || p[1] < 0 || p[2] < 0 || p[0] >= g.nx || p[1] >= g.ny ||
                    p[2] >= g.nz)
                    continue;
                const double d = in[g.at(p[0], p[1], p[2])] - c;
                flux += d / (1 + d * d * invK2);
            }
            out[g.at(i, j, k)] = float(c + kStep * flux);
        }
    }
}

}  // namespace

const char* toString(DenoiseMethod method) {
    switch (method) {
        case DenoiseMethod::Median:
            return "median";
        case DenoiseMethod::Bilateral:
            return "bilateral";
        case DenoiseMethod::Diffusion:
            return "diffusion";
    }
    return "median";
}

std::optional<DenoiseMethod> denoiseMethodFromString(std::string_view name) {
    for (auto m : {DenoiseMethod::Median, DenoiseMethod::Bilateral, DenoiseMethod::Diffusion}) {
        if (name == toString(m))
            return m;
    }
    return std::nullopt;
}

Result<Volume> denoise(const Volume& volume, const DenoiseOptions& o) {
    if (!(o.strength >= 0.1 && o.strength <= 10))
        return makeError(ErrorCode::InvalidArgument, "the denoising strength must be 0.1 to 10");
    // Two float copies plus the output.
    const std::uint64_t floats = std::uint64_t(volume.voxelCount()) * 8;
    if (floats > o.maxBytes)
        return makeError(ErrorCode::TooLarge, "denoising needs more than the memory limit");
    LUCENT_TRY(checkVolumeSize(volume.dims(), volume.type(), o.maxBytes - floats));
    const Grid g{volume.dims().x, volume.dims().y, volume.dims().z};
    const ValueRange range = volume.range();
    const double span = std::max(1e-6, range.max - range.min);
    const double noise = estimateNoise(toFloats(volume), g.nx, span);
    Result<std::vector<float>> filtered = makeError(ErrorCode::Internal, "no filter ran");
    switch (o.method) {
        case DenoiseMethod::Median: {
            const int r = std::max(1, int(std::lround(o.strength)));
            filtered = runPasses(volume, 1, o, [&](std::int64_t k, const auto& in, auto& out) {
                medianSlice(g, r, k, in, out);
            });
            break;
        }
        case DenoiseMethod::Bilateral: {
            const BilateralKernel kernel(1.2 * o.strength, 2.5 * noise * o.strength);
            filtered = runPasses(volume, 1, o, [&](std::int64_t k, const auto& in, auto& out) {
                bilateralSlice(g, kernel, k, in, out);
            });
            break;
        }
        case DenoiseMethod::Diffusion: {
            const int steps = std::max(1, int(std::lround(6 * o.strength)));
            const double conductance = 2 * noise * o.strength;
            filtered = runPasses(volume, steps, o, [&](std::int64_t k, const auto& in, auto& out) {
                diffusionSlice(g, conductance, k, in, out);
            });
            break;
        }
    }
    LUCENT_ASSIGN_OR_RETURN(const std::vector<float> samples, std::move(filtered));
    LUCENT_ASSIGN_OR_RETURN(Volume out,
                            Volume::create(volume.geometry(), volume.type(), o.maxBytes));
    out.info() = volume.info();
    out.info().notes.push_back(std::string("denoised: ") + toString(o.method) + ", strength " +
                               std::to_string(o.strength).substr(0, 4));
    visitVoxels(out, [&](auto voxels) {
        using T = std::remove_cv_t<typename decltype(voxels)::element_type>;
        for (std::size_t i = 0; i < voxels.size(); ++i)
            voxels[i] = roundToVoxel<T>(double(samples[i]));
    });
    return out;
}

}  // namespace lucent
