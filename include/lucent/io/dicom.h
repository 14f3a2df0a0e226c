// DICOM series and multi-frame reading (GDCM), and a series writer used by tests and
// `lucent convert`. Series are sorted by ImagePositionPatient projected on the slice normal.
#pragma once

#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/volume.h>

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace lucent::io {

// One series found in a directory. Holds no patient-identifying fields unless
// ReadOptions::readPatientFields asked for them.
struct DicomSeriesSummary {
    std::string seriesInstanceUid;
    std::string description;
    std::string modality;
    int imageCount = 0;  // image files (a multi-frame file counts its frames)
    int rows = 0;
    int columns = 0;
    std::string studyInstanceUid;
    std::string studyDescription;
    // The middle image along the slice normal (a thumbnail's): its file and frame.
    std::filesystem::path middleFile;
    std::int64_t middleFrame = 0;
    // The first file's PatientName, PatientID, ... (dicom::readPatientFields's pairs); only
    // with ReadOptions::readPatientFields (the viewer's study browser), never logged.
    std::vector<std::pair<std::string, std::string>> patientFields;
};

// True if the file has the DICM preamble or otherwise parses as DICOM.
bool isDicomFile(const std::filesystem::path& path);

// Every image series under a directory (recursively, or its own files only), most images
// first.
Result<std::vector<DicomSeriesSummary>> listDicomSeries(const std::filesystem::path& directory,
                                                        const ReadOptions& options = {},
                                                        bool recursive = true);

// A directory (series chosen by options.seriesUid or most images) or a single file
// (multi-frame or one slice).
Result<Volume> readDicom(const std::filesystem::path& path, const ReadOptions& options = {});

// One DICOM file held in memory (the fuzz entry point); `name` is used in messages.
Result<Volume> readDicomBuffer(std::span<const std::byte> data,
                               const ReadOptions& options = {},
                               const std::filesystem::path& name = "<memory>");

// Writes the volume as one CT/MR image file per k slice (int16 or uint16 with rescale as
// needed), with ImagePositionPatient/ImageOrientationPatient from the volume geometry.
Result<void> writeDicomSeries(const Volume& volume, const std::filesystem::path& directory);

}  // namespace lucent::io
