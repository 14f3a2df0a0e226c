#include <lucent/volume/modality_guess.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

namespace lucent {

namespace {

constexpr int kBins = 32;
constexpr std::int64_t kMaxSamples = 1 << 20;

// A histogram of a regular sample of the voxels over [range.min, range.max], and how many of
// them are exactly zero.
struct Sample {
    std::array<double, kBins> bins{};  // fractions of the samples
    double zeroFraction = 0;
};

Sample sampleValues(const Volume& volume, const ValueRange& range) {
    Sample s;
    const std::int64_t n = volume.voxelCount();
    if (n <= 0)
        return s;
    std::int64_t stride = std::max<std::int64_t>(1, n / kMaxSamples);
    if (stride > 1 && stride % volume.dims().x == 0)
        ++stride;  // not the same column every time
    const double width = range.max > range.min ? range.max - range.min : 1.0;
    std::array<std::int64_t, kBins> counts{};
    std::int64_t zeros = 0, total = 0;
    visitVoxels(volume, [&](auto span) {
        for (std::int64_t i = 0; i < n; i += stride) {
            const double v = static_cast<double>(span[static_cast<std::size_t>(i)]);
            if (!(v == v))
                continue;  // NaN
            const auto bin = std::clamp<std::int64_t>(
                static_cast<std::int64_t>((v - range.min) / width * kBins), 0, kBins - 1);
            ++counts[static_cast<std::size_t>(bin)];
            zeros += v == 0;
            ++total;
        }
    });
    if (total == 0)
        return s;
    for (int b = 0; b < kBins; ++b)
        s.bins[std::size_t(b)] = double(counts[std::size_t(b)]) / double(total);
    s.zeroFraction = double(zeros) / double(total);
    return s;
}

std::string percent(double fraction) {
    return std::to_string(int(std::lround(fraction * 100))) + "%";
}

// Ultrasound: the sweep's outside is exactly zero; inside, speckle makes the values fall off
// from the dark end with a long bright tail (reflectors), without a tissue peak.
bool looksLikeUltrasound(const Sample& s) {
    if (s.zeroFraction < 0.4)
        return false;
    // The non-zero part: bin 0 minus the zeros, then the rest.
    std::array<double, kBins> h = s.bins;
    h[0] = std::max(0.0, h[0] - s.zeroFraction);
    double total = 0, upper = 0;
    for (int b = 0; b < kBins; ++b) {
        total += h[std::size_t(b)];
        if (b >= kBins / 2)
            upper += h[std::size_t(b)];
    }
    if (total <= 0)
        return false;
    const auto mode = std::max_element(h.begin(), h.end()) - h.begin();
    return mode < kBins / 8 && upper / total >= 0.15;
}

// MR: a dark background (air) and a tissue peak that rises well out of the valley below it.
bool looksLikeMr(const Sample& s) {
    if (s.bins[0] < 0.2)
        return false;
    const auto mode = std::max_element(s.bins.begin() + 1, s.bins.end()) - s.bins.begin();
    if (mode < 3 || mode > kBins - 4)
        return false;
    const double valley = *std::min_element(s.bins.begin() + 1, s.bins.begin() + mode);
    return s.bins[std::size_t(mode)] >= 2 * valley && s.bins[std::size_t(mode)] > 0.01;
}

// v rounded half away from zero, in full: int(lround(v)) wrapped below -2^31 (-3e9 read as
// 1294967296) and lround is undefined past the range of long.
std::string wholeNumber(double v) {
    if (std::abs(v) < 9e18)
        return std::to_string(std::llround(v));
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return text;
}

std::string upper(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    return text;
}

}  // namespace

std::string ModalityGuess::describe() const {
    if (modality.empty())
        return "unknown modality";
    return guessed ? modality + " (guessed: " + reason + ")" : modality;
}

ModalityGuess guessModality(const Volume& volume, const ValueRange& range) {
    std::string tag = upper(volume.info().modality);
    if (tag == "MRI")
        tag = "MR";
    if (!tag.empty())
        return {tag, "modality tag", false};
    if (range.min <= -900) {
        return {"CT", "values down to " + wholeNumber(range.min) + ", as HU air", true};
    }
    if (volume.info().sourceFormat == "nifti" && range.min >= 0)
        return {"MR", "NIfTI, positive values", true};
    if (volume.type() == VoxelType::UInt8 && range.min >= 0) {
        const Sample s = sampleValues(volume, range);
        if (looksLikeUltrasound(s)) {
            return {
                "US",
                "8-bit, " + percent(s.zeroFraction) + " zero background, speckle-like histogram",
                true};
        }
        if (looksLikeMr(s))
            return {"MR", "8-bit, dark background, tissue peak", true};
    }
    return {"", "no modality tag; the values fit no rule", false};
}

ModalityGuess guessModality(const Volume& volume) {
    return guessModality(volume, volume.range());
}

}  // namespace lucent
