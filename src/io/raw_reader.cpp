// STUB: replaced by the real raw reader.
#include <lucent/io/raw.h>

namespace lucent::io {
Result<Volume> readRaw(const std::filesystem::path& p, const ReadOptions&) {
    return makeError(ErrorCode::Unsupported, "raw is not implemented yet", p);
}
}  // namespace lucent::io
