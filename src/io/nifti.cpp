// STUB: replaced by the real Nifti reader/writer.
#include <lucent/io/nifti.h>

namespace lucent::io {
bool looksLikeNifti(std::span<const std::byte>) { return false; }
Result<Volume> readNifti(const std::filesystem::path& path, const ReadOptions&) {
    return makeError(ErrorCode::Unsupported, "Nifti reading is not implemented yet", path);
}
Result<Volume> readNiftiBytes(std::span<const std::byte>, const ReadOptions&, const std::filesystem::path& path) {
    return makeError(ErrorCode::Unsupported, "Nifti reading is not implemented yet", path);
}
Result<void> writeNifti(const Volume&, const std::filesystem::path& path) {
    return makeError(ErrorCode::Unsupported, "Nifti writing is not implemented yet", path);
}
}  // namespace lucent::io
