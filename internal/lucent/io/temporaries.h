// Temporary outputs that must not outlive the process: AtomicFile and AtomicFolder register
// their temporaries here, and a program's SIGINT/SIGTERM handler calls
// removeTemporaries() (async-signal-safe) so that an interrupted write leaves nothing behind.
// The library never installs signal handlers itself.
#pragma once

#include <filesystem>

namespace lucent::io {

// Registers a temporary file, or a folder (removed with everything inside it, nested folders
// included, as an OME-Zarr pyramid has).
// Returns a slot for unregisterTemporary, or -1 when the fixed-size table is full (the
// temporary is then only removed by its owner's normal clean-up).
int registerTemporary(const std::filesystem::path& path, bool folder = false);
void unregisterTemporary(int slot);

// Removes every registered temporary with unlink/rmdir only: safe inside a signal handler.
void removeTemporaries() noexcept;

}  // namespace lucent::io
