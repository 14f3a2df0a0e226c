// STUB: replaced by the real MetaImage reader/writer.
#include <lucent/io/metaimage.h>

namespace lucent::io {
bool looksLikeMetaImage(std::span<const std::byte>) { return false; }
Result<Volume> readMetaImage(const std::filesystem::path& path, const ReadOptions&) {
    return makeError(ErrorCode::Unsupported, "MetaImage reading is not implemented yet", path);
}
Result<Volume> readMetaImageBytes(std::span<const std::byte>, const ReadOptions&, const std::filesystem::path& path) {
    return makeError(ErrorCode::Unsupported, "MetaImage reading is not implemented yet", path);
}
Result<void> writeMetaImage(const Volume&, const std::filesystem::path& path) {
    return makeError(ErrorCode::Unsupported, "MetaImage writing is not implemented yet", path);
}
}  // namespace lucent::io
