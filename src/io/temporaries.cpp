// A fixed table of C strings: a signal handler may neither allocate nor take locks, so the
// paths are copied in when registered and only read (with unlink/rmdir) when removed.
#include <dirent.h>
#include <fcntl.h>
#include <lucent/io/temporaries.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <climits>
#include <cstring>

namespace lucent::io {

namespace {

constexpr int kSlots = 64;

struct Slot {
    std::atomic<int> state{0};  // 0 free, 1 being filled, 2 registered file, 3 registered folder
    char path[PATH_MAX] = {};
};

Slot gSlots[kSlots];

// Nested folders this deep at most are removed (an OME-Zarr pyramid is level/z/y/x: 4).
constexpr int kMaxDepth = 8;

// Everything inside the folder `name` (relative to `parent`), depth first, then the folder;
// getdents64, openat and unlinkat are plain system calls. Symbolic links are removed, never
// followed.
void removeTree(int parent, const char* name, int depth) noexcept {
    const int fd = ::openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd >= 0) {
        alignas(8) char buffer[4096];
        for (;;) {
            const long n = ::syscall(SYS_getdents64, fd, buffer, sizeof buffer);
            if (n <= 0)
                break;
            for (long offset = 0; offset < n;) {
                struct Entry {
                    ino64_t ino;
                    off64_t off;
                    unsigned short reclen;
                    unsigned char type;
                    char name[1];
                };
                const auto* e = reinterpret_cast<const Entry*>(buffer + offset);
                if (std::strcmp(e->name, ".") != 0 && std::strcmp(e->name, "..") != 0 &&
                    ::unlinkat(fd, e->name, 0) != 0 && depth < kMaxDepth)
                    removeTree(fd, e->name, depth + 1);  // a folder (EISDIR)
                offset += e->reclen;
            }
        }
        ::close(fd);
    }
    ::unlinkat(parent, name, AT_REMOVEDIR);
}

}  // namespace

int registerTemporary(const std::filesystem::path& path, bool folder) {
    const std::string& s = path.native();
    if (s.size() >= PATH_MAX)
        return -1;
    for (int i = 0; i < kSlots; ++i) {
        int expected = 0;
        if (!gSlots[i].state.compare_exchange_strong(expected, 1))
            continue;
        std::memcpy(gSlots[i].path, s.c_str(), s.size() + 1);
        gSlots[i].state.store(folder ? 3 : 2);
        return i;
    }
    return -1;
}

void unregisterTemporary(int slot) {
    if (slot >= 0 && slot < kSlots)
        gSlots[slot].state.store(0);
}

void removeTemporaries() noexcept {
    // Files first: a registered file may lie inside a registered folder.
    for (auto& slot : gSlots) {
        if (slot.state.load() == 2)
            ::unlink(slot.path);
    }
    for (auto& slot : gSlots) {
        if (slot.state.load() == 3)
            removeTree(AT_FDCWD, slot.path, 0);
    }
}

}  // namespace lucent::io
