// STUB: replaced by the real image stack reader.
#include <lucent/io/image_stack.h>

namespace lucent::io {
bool isSliceImageFile(const std::filesystem::path&) { return false; }
bool naturalLess(const std::string& a, const std::string& b) { return a < b; }
Result<std::vector<std::filesystem::path>> listStackFiles(const std::filesystem::path& p) {
    return makeError(ErrorCode::Unsupported, "image stacks are not implemented yet", p);
}
Result<Volume> readImageStack(const std::filesystem::path& p, const ReadOptions&) {
    return makeError(ErrorCode::Unsupported, "image stacks are not implemented yet", p);
}
}  // namespace lucent::io
