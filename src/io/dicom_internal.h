// Private to the DICOM reader: what one file's header says (no patient-identifying fields),
// and the pixel decoding step. GDCM types stay inside the .cpp files.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/volume.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace gdcm {
class Reader;
}

namespace lucent::io::dicom {

// A file on disk, or bytes in memory (the fuzz entry point).
struct Source {
    std::filesystem::path path;                 // also the name used in messages
    std::shared_ptr<const std::string> memory;  // set: read these bytes instead of path
};

// Points a GDCM reader (or ImageReader) at the source: the returned stream holds the bytes of
// an in-memory source and must outlive the read (null for a file).
std::unique_ptr<std::istringstream> attachSource(gdcm::Reader& reader, const Source& source);

// The size of the top-level PixelData as stored: how many bytes it holds, or for
// encapsulated (compressed) data its fragments, so a header cannot promise more frames than
// the file holds.
struct PixelDataExtent {
    bool present = false;
    bool encapsulated = false;
    std::uint64_t bytes = 0;     // value length, or the sum of the fragments' lengths
    std::int64_t fragments = 0;  // encapsulated: items after the Basic Offset Table
};

// The header facts of one DICOM file that the volume assembly needs.
struct FileHeader {
    Source source;
    std::string sopClassUid;
    std::string transferSyntax;
    std::string seriesUid;
    std::string modality;
    std::string description;
    std::string studyUid;  // the study browser's grouping (not identifying by itself)
    std::string studyDescription;
    std::string photometric;  // e.g. "MONOCHROME2"
    int rows = 0;
    int columns = 0;
    std::int64_t frames = 1;
    int samplesPerPixel = 1;
    int bitsAllocated = 0;
    int bitsStored = 0;
    int highBit = -1;
    int pixelRepresentation = 0;  // 0 unsigned, 1 two's complement
    bool hasPixelData = false;
    std::uint64_t pixelDataOffset = 0;  // where the PixelData value starts (not deflated)
    std::uint64_t fileSize = 0;
    PixelDataExtent pixelExtent;  // what PixelData holds (from the structural check)
    // DICOM PS3.3 C.7.6.2.1.1: row direction then column direction.
    std::optional<std::array<double, 6>> orientation;
    // DICOM PixelSpacing: [spacing between rows (along j), spacing between columns (along i)].
    std::optional<std::array<double, 2>> pixelSpacing;
    std::optional<Vec3d> position;                     // ImagePositionPatient of frame 0
    std::vector<std::optional<Vec3d>> framePositions;  // enhanced objects: one per frame
    double sliceThickness = 0;
    double spacingBetweenSlices = 0;
    double slope = 1;
    double intercept = 0;
    int instanceNumber = 0;

    std::string name() const { return source.path.string(); }
    bool isDirectoryFile() const;
};

// What the structural check learned: the file meta (if any) and the data set encoding.
struct Structure {
    bool hasMeta = false;
    std::string mediaStorageSopClass;
    std::string transferSyntax;
    PixelDataExtent pixelData;
};

// Walks every element, item and pixel-data fragment and checks each lies inside the file
// (size bytes), so that GDCM never reads past the end (its asserts would abort). A deflated
// data set is inflated for the walk, refused (TooLarge) beyond maxBytes (the memory limit:
// GDCM inflates all of it again to read the pixels).
Result<Structure> validateStructure(const Source& source,
                                    std::uint64_t size,
                                    std::uint64_t maxBytes);

// PatientName, PatientID, birth date, sex, age, study date, accession number, institution and
// referring physician, as (keyword, value) pairs; only for `--show-phi`.
std::vector<std::pair<std::string, std::string>> readPatientFields(const Source& source);

// Reads the header only (stops before PixelData); maxBytes bounds a deflated data set.
Result<FileHeader> readHeader(const Source& source, std::uint64_t maxBytes);

// The storage type and value mapping of one series.
struct PixelPlan {
    VoxelType type = VoxelType::Float32;
    bool luminance = false;  // colour input converted to luminance
    // Float32 chosen only because the header's value range does not fit int16 although the
    // rescale is integral: the caller may narrow to int16 after looking at the values.
    bool mayNarrowToInt16 = false;
};

// Chooses the smallest storage type that holds every physical value exactly.
Result<PixelPlan> planPixels(const std::vector<const FileHeader*>& files, const std::string& name);

// One decoded frame destination: frame `frame` of the file goes to dst (rows*columns values).
struct FrameTarget {
    std::int64_t frame = 0;
    void* dst = nullptr;
};

// Decodes a file's pixel data (any transfer syntax GDCM decodes) and writes physical values
// (rescaled; MONOCHROME1 values as stored, see VolumeInfo::displayInverted) of type plan.type
// into each target.
Result<void> decodeFrames(const FileHeader& header,
                          const PixelPlan& plan,
                          const std::vector<FrameTarget>& targets,
                          std::uint64_t maxBytes);

// Silences GDCM's own printing (library code never prints).
void quietGdcm();

}  // namespace lucent::io::dicom
