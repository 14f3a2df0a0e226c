// AtomicFile with POSIX calls, so that every write, fsync and close result can be checked.
#include <fcntl.h>
#include <lucent/io/file_util.h>
#include <lucent/io/temporaries.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace lucent::io {

namespace fs = std::filesystem;

Error AtomicFile::ioError(const std::string& what, int error) const {
    std::string message = what + ": " + std::strerror(error);
    if (error == ENOSPC || error == EDQUOT)
        message += " (disk full?)";
    return makeError(ErrorCode::Io, message, path_);
}

Result<AtomicFile> AtomicFile::create(const fs::path& path) {
    AtomicFile f;
    f.path_ = path;
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
        if (S_ISDIR(st.st_mode)) {
            return makeError(ErrorCode::InvalidArgument, "is a folder; expected a file name", path);
        }
        if (!S_ISCHR(st.st_mode) && !S_ISFIFO(st.st_mode)) {
            return makeError(
                ErrorCode::InvalidArgument,
                "is not a regular file, character device or FIFO; refusing to write into it", path);
        }
        // A device or FIFO is written in place: renaming over it would replace the node.
        // O_NONBLOCK: opening a FIFO nobody reads fails (ENXIO) instead of waiting forever.
        f.fd_ = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
        if (f.fd_ < 0) {
            if (errno == ENXIO)
                return makeError(ErrorCode::Io, "is a FIFO that nobody reads; refusing to wait",
                                 path);
            return f.ioError("cannot open for writing", errno);
        }
        ::fcntl(f.fd_, F_SETFL, ::fcntl(f.fd_, F_GETFL) & ~O_NONBLOCK);
        f.direct_ = true;
        return f;
    }
    f.tempPath_ = path;
    f.tempPath_ += ".tmp-" + std::to_string(::getpid());
    f.fd_ = ::open(f.tempPath_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (f.fd_ < 0) {
        return makeError(ErrorCode::Io,
                         std::string("cannot create output file: ") + std::strerror(errno) +
                             " (does the folder exist and is it writable?)",
                         path);
    }
    f.slot_ = registerTemporary(f.tempPath_);
    return f;
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : path_(std::move(other.path_)),
      tempPath_(std::move(other.tempPath_)),
      fd_(other.fd_),
      slot_(other.slot_),
      errno_(other.errno_),
      direct_(other.direct_),
      finished_(other.finished_),
      committed_(other.committed_) {
    other.fd_ = -1;
    other.slot_ = -1;
    other.committed_ = true;  // the moved-from object must not delete the temp file
}

AtomicFile::~AtomicFile() {
    if (fd_ >= 0)
        ::close(fd_);
    if (!committed_ && !direct_ && !tempPath_.empty())
        ::unlink(tempPath_.c_str());
    unregisterTemporary(slot_);
}

void AtomicFile::write(std::span<const std::byte> data) {
    const auto* p = reinterpret_cast<const char*>(data.data());
    std::size_t left = data.size();
    while (left > 0 && errno_ == 0 && fd_ >= 0) {
        const ssize_t n = ::write(fd_, p, std::min<std::size_t>(left, std::size_t{1} << 30));
        if (n < 0) {
            if (errno == EINTR)
                continue;
            errno_ = errno;
        } else if (n == 0) {
            errno_ = ENOSPC;
        } else {
            p += n;
            left -= std::size_t(n);
        }
    }
}

void AtomicFile::write(const std::string& text) {
    write(std::as_bytes(std::span(text.data(), text.size())));
}

Result<void> AtomicFile::finish() {
    if (finished_)
        return {};
    if (errno_ != 0)
        return ioError("write failed", errno_);
    // Devices and FIFOs may not support fsync (EINVAL); a regular file must reach the disk.
    if (::fsync(fd_) != 0 &&
        !(direct_ && (errno == EINVAL || errno == EROFS || errno == ENOTSUP))) {
        return ioError("write failed", errno);
    }
    const int closed = ::close(fd_);
    fd_ = -1;
    if (closed != 0 && errno != EINTR)
        return ioError("write failed", errno);
    finished_ = true;
    return {};
}

Result<void> AtomicFile::commit() {
    LUCENT_TRY(finish());
    if (!direct_) {
        if (::rename(tempPath_.c_str(), path_.c_str()) != 0) {
            return ioError("cannot rename the temporary file into place", errno);
        }
    }
    committed_ = true;
    unregisterTemporary(slot_);
    slot_ = -1;
    return {};
}

}  // namespace lucent::io
