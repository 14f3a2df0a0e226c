#include "companion_input.h"

#include <unistd.h>

namespace lucent::cli {

Result<Volume> loadCompanion(const std::string& path, const InputOptions& input) {
    LUCENT_ASSIGN_OR_RETURN(const io::ReadOptions inputOptions, toReadOptions(input));
    io::ReadOptions options;
    options.maxBytes = inputOptions.maxBytes;
    options.threads = inputOptions.threads;
    options.allowExternalData = inputOptions.allowExternalData;
    options.warn = inputOptions.warn;
    return openQuietly(path, options);
}

void warn(const std::string& message) {
    ::dprintf(diagnosticFd(), "lucent: warning: %s\n", message.c_str());
}

}  // namespace lucent::cli
