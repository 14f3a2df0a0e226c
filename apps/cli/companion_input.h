// Volumes read beside INPUT (a segmentation, an overlay): read with INPUT's memory, thread and
// external-data limits, but not its geometry overrides, which describe INPUT alone.
#pragma once

#include <string>

#include "cli_common.h"

namespace lucent::cli {

Result<Volume> loadCompanion(const std::string& path, const InputOptions& input);

// "lucent: warning: <message>" on the real stderr.
void warn(const std::string& message);

}  // namespace lucent::cli
