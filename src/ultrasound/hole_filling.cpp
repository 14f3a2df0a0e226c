#include "ultrasound/hole_filling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace lucent::ultrasound {

namespace {

using Type = HoleFillingElement::Type;

// Half of the 26 neighbour directions: each stick runs both ways along one of them.
constexpr std::array<std::array<int, 3>, 13> kStickDirections{{{1, 0, 0},
                                                               {0, 1, 0},
                                                               {0, 0, 1},
                                                               {1, 1, 0},
                                                               {1, -1, 0},
                                                               {1, 0, 1},
                                                               {1, 0, -1},
                                                               {0, 1, 1},
                                                               {0, 1, -1},
                                                               {1, 1, 1},
                                                               {1, 1, -1},
                                                               {1, -1, 1},
                                                               {1, -1, -1}}};

class HoleFiller {
public:
    HoleFiller(const Vec3i& dims,
               const std::vector<float>& values,
               const std::vector<std::uint8_t>& known,
               const std::vector<float>& accumulated)
        : d_(dims), values_(values), known_(known), accumulated_(accumulated) {}

    std::optional<float> fill(int i, int j, int k, const HoleFillingElement& e) const {
        return e.type == Type::Stick ? stick(i, j, k, e) : kernel(i, j, k, e);
    }

private:
    bool inside(int i, int j, int k) const {
        return i >= 0 && j >= 0 && k >= 0 && i < d_.x && j < d_.y && k < d_.z;
    }
    std::size_t at(int i, int j, int k) const {
        return std::size_t(i) +
               std::size_t(d_.x) * (std::size_t(j) + std::size_t(d_.y) * std::size_t(k));
    }

    // The nearest known voxel along a direction within `limit` steps: its step count, or 0.
    int walk(int i, int j, int k, const std::array<int, 3>& d, int sign, int limit) const {
        for (int s = 1; s <= limit; ++s) {
            const int x = i + sign * s * d[0], y = j + sign * s * d[1], z = k + sign * s * d[2];
            if (!inside(x, y, z))
                return 0;
            if (known_[at(x, y, z)])
                return s;
        }
        return 0;
    }

    // Sticks: along each direction, the known voxels nearest on both sides, interpolated
    // linearly; the average of the shortest sticks.
    std::optional<float> stick(int i, int j, int k, const HoleFillingElement& e) const {
        struct Stick {
            double length;
            double value;
        };
        std::array<Stick, 13> sticks{};
        int count = 0;
        for (const auto& d : kStickDirections) {
            const int a = walk(i, j, k, d, +1, e.stickLengthLimit);
            const int b = a ? walk(i, j, k, d, -1, e.stickLengthLimit) : 0;
            if (!b)
                continue;
            const double va = values_[at(i + a * d[0], j + a * d[1], k + a * d[2])];
            const double vb = values_[at(i - b * d[0], j - b * d[1], k - b * d[2])];
            const double unit = std::sqrt(double(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
            sticks[std::size_t(count++)] = {(a + b) * unit, (va * b + vb * a) / (a + b)};
        }
        if (!count)
            return std::nullopt;
        std::stable_sort(sticks.begin(), sticks.begin() + count,
                         [](const Stick& x, const Stick& y) { return x.length < y.length; });
        const int use = std::min(count, e.numberOfSticksToUse);
        double sum = 0;
        for (int s = 0; s < use; ++s) sum += sticks[std::size_t(s)].value;
        return float(sum / use);
    }

    // Kernels over the size^3 neighbourhood's known voxels.
    std::optional<float> kernel(int i, int j, int k, const HoleFillingElement& e) const {
        const int h = e.size / 2;
        int knownCount = 0, total = 0;
        double sum = 0, weights = 0, nearest = 1e300;
        for (int z = k - h; z <= k + h; ++z) {
            for (int y = j - h; y <= j + h; ++y) {
                for (int x = i - h; x <= i + h; ++x) {
                    if (x == i && y == j && z == k)
                        continue;
                    ++total;
                    if (!inside(x, y, z) || !known_[at(x, y, z)])
                        continue;
                    ++knownCount;
                    const double d2 =
                        double((x - i) * (x - i) + (y - j) * (y - j) + (z - k) * (z - k));
                    const double v = values_[at(x, y, z)];
                    double w = 1;
                    switch (e.type) {
                        case Type::NearestNeighbor:
                            if (d2 < nearest - 1e-9) {
                                nearest = d2;
                                sum = 0;
                                weights = 0;
                            } else if (d2 > nearest + 1e-9) {
                                continue;
                            }
                            break;
                        case Type::Gaussian:
                            w = std::exp(-d2 / (2 * e.stdevVoxels * e.stdevVoxels));
                            break;
                        case Type::GaussianAccumulation:
                            w = std::exp(-d2 / (2 * e.stdevVoxels * e.stdevVoxels)) *
                                double(accumulated_[at(x, y, z)]);
                            break;
                        case Type::DistanceWeightInverse:
                            w = 1 / std::sqrt(d2);
                            break;
                        case Type::Stick:
                            break;
                    }
                    sum += w * v;
                    weights += w;
                }
            }
        }
        if (!knownCount || !(weights > 0) ||
            double(knownCount) < e.minimumKnownVoxelsRatio * double(total))
            return std::nullopt;
        return float(sum / weights);
    }

    const Vec3i d_;
    const std::vector<float>& values_;
    const std::vector<std::uint8_t>& known_;
    const std::vector<float>& accumulated_;
};

}  // namespace

const char* toString(HoleFillingElement::Type type) {
    switch (type) {
        case Type::Stick:
            return "STICK";
        case Type::NearestNeighbor:
            return "NEAREST_NEIGHBOR";
        case Type::Gaussian:
            return "GAUSSIAN";
        case Type::GaussianAccumulation:
            return "GAUSSIAN_ACCUMULATION";
        case Type::DistanceWeightInverse:
            return "DISTANCE_WEIGHT_INVERSE";
    }
    return "STICK";
}

Result<void> checkHoleFillingElement(const HoleFillingElement& e) {
    const auto bad = [&](const std::string& what) {
        return makeError(ErrorCode::InvalidArgument,
                         std::string("hole filling ") + toString(e.type) + ": " + what);
    };
    if (e.type == Type::Stick) {
        if (e.stickLengthLimit < 1 || e.stickLengthLimit > 64)
            return bad("StickLengthLimit must be 1 to 64 voxels");
        if (e.numberOfSticksToUse < 1 || e.numberOfSticksToUse > 13)
            return bad("NumberOfSticksToUse must be 1 to 13");
        return {};
    }
    if (e.size < 3 || e.size > 15 || e.size % 2 == 0)
        return bad("Size must be an odd number of voxels from 3 to 15");
    if (!(e.minimumKnownVoxelsRatio >= 0 && e.minimumKnownVoxelsRatio <= 1))
        return bad("MinimumKnownVoxelsRatio must be 0 to 1");
    if ((e.type == Type::Gaussian || e.type == Type::GaussianAccumulation) &&
        !(e.stdevVoxels > 0 && e.stdevVoxels <= 100))
        return bad("Stdev must be above 0 and at most 100 voxels");
    return {};
}

std::int64_t fillHoles(const Vec3i& dims,
                       std::vector<float>& values,
                       std::vector<std::uint8_t>& known,
                       const std::vector<float>& accumulated,
                       const std::vector<HoleFillingElement>& elements,
                       int threads) {
    std::vector<float> filled(values.size(), 0);
    std::vector<std::uint8_t> isFilled(values.size(), 0);
    const HoleFiller filler(dims, values, known, accumulated);
    parallelFor(
        dims.z,
        [&](std::int64_t k) {
            for (int j = 0; j < dims.y; ++j) {
                for (int i = 0; i < dims.x; ++i) {
                    const std::size_t at =
                        std::size_t(i) +
                        std::size_t(dims.x) *
                            (std::size_t(j) + std::size_t(dims.y) * std::size_t(k));
                    if (known[at])
                        continue;
                    for (const HoleFillingElement& e : elements) {
                        if (auto v = filler.fill(i, j, int(k), e)) {
                            filled[at] = *v;
                            isFilled[at] = 1;
                            break;
                        }
                    }
                }
            }
        },
        threads);
    std::int64_t count = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (isFilled[i]) {
            values[i] = filled[i];
            known[i] = 1;
            ++count;
        }
    }
    return count;
}

}  // namespace lucent::ultrasound
