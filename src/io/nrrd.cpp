// STUB: replaced by the real Nrrd reader/writer.
#include <lucent/io/nrrd.h>

namespace lucent::io {
bool looksLikeNrrd(std::span<const std::byte>) { return false; }
Result<Volume> readNrrd(const std::filesystem::path& path, const ReadOptions&) {
    return makeError(ErrorCode::Unsupported, "Nrrd reading is not implemented yet", path);
}
Result<Volume> readNrrdBytes(std::span<const std::byte>, const ReadOptions&, const std::filesystem::path& path) {
    return makeError(ErrorCode::Unsupported, "Nrrd reading is not implemented yet", path);
}
Result<void> writeNrrd(const Volume&, const std::filesystem::path& path) {
    return makeError(ErrorCode::Unsupported, "Nrrd writing is not implemented yet", path);
}
}  // namespace lucent::io
