// STUB: replaced by the real GDCM-based reader.
#include <lucent/io/dicom.h>

namespace lucent::io {
bool isDicomFile(const std::filesystem::path&) { return false; }
Result<std::vector<DicomSeriesSummary>> listDicomSeries(const std::filesystem::path& d, const ReadOptions&) {
    return makeError(ErrorCode::Unsupported, "DICOM is not implemented yet", d);
}
Result<Volume> readDicom(const std::filesystem::path& p, const ReadOptions&) {
    return makeError(ErrorCode::Unsupported, "DICOM is not implemented yet", p);
}
Result<void> writeDicomSeries(const Volume&, const std::filesystem::path& d) {
    return makeError(ErrorCode::Unsupported, "DICOM writing is not implemented yet", d);
}
}  // namespace lucent::io
