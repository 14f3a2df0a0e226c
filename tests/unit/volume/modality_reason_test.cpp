// The CT guess's reason names the lowest value as it is, also beyond 32 bits (issue 13, item 5:
// int(lround(min)) wrapped -3e9 to 1294967296 and is undefined past the range of long).
#include <gtest/gtest.h>
#include <lucent/volume/modality_guess.h>

#include <string>

namespace lucent {
namespace {

std::string reasonForMinimum(double minimum) {
    auto v = Volume::create({{4, 4, 4}}, VoxelType::Float32);
    EXPECT_TRUE(v);
    v->setValue(0, 0, 0, minimum);
    const ModalityGuess g = guessModality(*v);
    EXPECT_EQ(g.modality, "CT");
    return g.reason;
}

TEST(ModalityGuess, ReasonShowsTheMinimumInFull) {
    EXPECT_EQ(reasonForMinimum(-1024), "values down to -1024, as HU air");
    EXPECT_EQ(reasonForMinimum(-1000.5), "values down to -1001, as HU air");  // half away from 0
    EXPECT_EQ(reasonForMinimum(-3e9), "values down to -3000000000, as HU air");
    EXPECT_EQ(reasonForMinimum(-1e30), "values down to -1e+30, as HU air");
}

}  // namespace
}  // namespace lucent
