// guessModality: the tag wins; without one the values and the format decide. Oracles: what
// SOURCES.md says each shared dataset is (acquired modality), and volumes built here.
#include <gtest/gtest.h>
#include <lucent/io/open.h>
#include <lucent/volume/modality_guess.h>
#include <lucent/volume/phantom.h>

#include "support/test_support.h"

namespace lucent {

namespace {
Volume filled(VoxelType type, const std::string& format, double value) {
    auto v = Volume::create({{8, 8, 8}}, type);
    EXPECT_TRUE(v);
    for (std::int64_t k = 0; k < 8; ++k)
        for (std::int64_t j = 0; j < 8; ++j)
            for (std::int64_t i = 0; i < 8; ++i) v->setValue(i, j, k, i == 0 ? value : 10);
    v->info().sourceFormat = format;
    return std::move(v).value();
}

ModalityGuess guessFile(const std::filesystem::path& path) {
    auto v = io::open(path);
    EXPECT_TRUE(v) << (v ? "" : v.error().describe());
    return v ? guessModality(*v) : ModalityGuess{};
}
}  // namespace

TEST(ModalityGuess, TheTagWins) {
    Volume v = filled(VoxelType::Int16, "nifti", -1000);
    v.info().modality = "mri";
    const ModalityGuess g = guessModality(v);
    EXPECT_EQ(g.modality, "MR");
    EXPECT_FALSE(g.guessed);
    EXPECT_EQ(g.describe(), "MR");
}

TEST(ModalityGuess, HuAirIsCtAndNiftiPositiveIsMr) {
    const ModalityGuess ct = guessModality(filled(VoxelType::Int16, "metaimage", -1024));
    EXPECT_EQ(ct.modality, "CT");
    EXPECT_TRUE(ct.guessed);
    const ModalityGuess mr = guessModality(filled(VoxelType::Int16, "nifti", 0));
    EXPECT_EQ(mr.modality, "MR");
    EXPECT_EQ(mr.describe(), "MR (guessed: NIfTI, positive values)");
    const ModalityGuess none = guessModality(filled(VoxelType::Int16, "nrrd", 0));
    EXPECT_EQ(none.modality, "");
    EXPECT_FALSE(none.guessed);
    EXPECT_EQ(none.describe(), "unknown modality");
}

TEST(ModalityGuess, SharedChrisT1NiftiIsMr) {
    LUCENT_REQUIRE_DATA(path, "mri_t1_head_chris_nifti/chris_t1.nii.gz");
    const ModalityGuess g = guessFile(path);
    EXPECT_EQ(g.modality, "MR");
    EXPECT_TRUE(g.guessed);
    EXPECT_NE(g.reason.find("NIfTI"), std::string::npos) << g.reason;
}

TEST(ModalityGuess, SharedUltrasoundMetaImageIsUs) {
    LUCENT_REQUIRE_DATA(path, "us_3d_spine_phantom_plus/SpinePhantomFreehandReconstructed.mha");
    const ModalityGuess g = guessFile(path);
    EXPECT_EQ(g.modality, "US") << g.describe();
    EXPECT_NE(g.reason.find("speckle"), std::string::npos) << g.reason;
    LUCENT_REQUIRE_DATA(other,
                        "us_3d_spine_phantom_plus/vtkVolumeReconstructorTestNNMEANvolumeRef.mha");
    EXPECT_EQ(guessFile(other).modality, "US");
}

TEST(ModalityGuess, SharedCtDicomKeepsItsTag) {
    LUCENT_REQUIRE_DATA(path, "ct_head_phantom_philips_1mm_dicom");
    const ModalityGuess g = guessFile(path);
    EXPECT_EQ(g.modality, "CT");
    EXPECT_FALSE(g.guessed);
}

TEST(ModalityGuess, SharedFlairNrrdIsMr) {
    LUCENT_REQUIRE_DATA(path, "mri_flair_nrrd/FLAIR.nrrd");
    const ModalityGuess g = guessFile(path);
    EXPECT_EQ(g.modality, "MR") << g.describe();
    EXPECT_TRUE(g.guessed);
}

TEST(ModalityGuess, SharedNonMedicalDensityMapIsNotUltrasound) {
    // An electron-density map: 8-bit with a large zero background, but no speckle tail.
    LUCENT_REQUIRE_DATA(path, "classic_ironprot_vtk/ironProt.mhd");
    EXPECT_NE(guessFile(path).modality, "US");
}

}  // namespace lucent
