#include <fcntl.h>
#include <lucent/core/text_file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

namespace lucent {

namespace {

struct Fd {
    int fd = -1;
    ~Fd() {
        if (fd >= 0)
            ::close(fd);
    }
};

std::string mib(std::uint64_t bytes) {
    return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB";
}

}  // namespace

Result<std::string> readTextFile(const std::filesystem::path& path,
                                 const std::string& what,
                                 std::uint64_t maxBytes) {
    // O_NONBLOCK: opening a FIFO without a writer would otherwise wait forever.
    Fd file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
    if (file.fd < 0) {
        const int err = errno;
        if (err == ENOENT || err == ENOTDIR)
            return makeError(ErrorCode::NotFound, what + " not found", path);
        return makeError(ErrorCode::Io, "cannot open the " + what + ": " + std::strerror(err),
                         path);
    }
    struct stat st {};
    if (::fstat(file.fd, &st) != 0) {
        return makeError(ErrorCode::Io, "cannot read the " + what + ": " + std::strerror(errno),
                         path);
    }
    if (S_ISDIR(st.st_mode)) {
        return makeError(ErrorCode::InvalidFormat, "is a folder; expected a " + what, path);
    }
    if (!S_ISREG(st.st_mode)) {
        return makeError(
            ErrorCode::InvalidFormat,
            "is not a regular file (a device, FIFO or socket); the " + what + " must be a file",
            path);
    }
    if (std::uint64_t(st.st_size) > maxBytes) {
        return makeError(ErrorCode::TooLarge,
                         "the " + what + " is " + mib(std::uint64_t(st.st_size)) +
                             "; the limit is " + mib(maxBytes),
                         path);
    }
    // Read at most maxBytes + 1, in case the file grows while it is read.
    std::string text;
    char buffer[1 << 16];
    while (true) {
        const ssize_t n = ::read(file.fd, buffer, sizeof buffer);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            return makeError(ErrorCode::Io, "cannot read the " + what + ": " + std::strerror(errno),
                             path);
        }
        if (n == 0)
            break;
        text.append(buffer, std::size_t(n));
        if (text.size() > maxBytes) {
            return makeError(ErrorCode::TooLarge,
                             "the " + what + " is larger than " + mib(maxBytes), path);
        }
    }
    return text;
}

namespace {

// A SAX pass that builds nothing: it only checks duplicate keys and depth, and keeps the
// parser's own message for syntax errors (trailing characters included).
class StrictChecker : public nlohmann::json_sax<nlohmann::json> {
public:
    std::string problem;

    bool null() override { return true; }
    bool boolean(bool) override { return true; }
    bool number_integer(number_integer_t) override { return true; }
    bool number_unsigned(number_unsigned_t) override { return true; }
    bool number_float(number_float_t, const string_t&) override { return true; }
    bool string(string_t&) override { return true; }
    bool binary(binary_t&) override { return true; }
    bool start_object(std::size_t) override {
        keys_.emplace_back();
        return deeper();
    }
    bool key(string_t& k) override {
        if (!keys_.back().insert(k).second) {
            problem = "duplicate key \"" + k + "\"";
            return false;
        }
        return true;
    }
    bool end_object() override {
        keys_.pop_back();
        --depth_;
        return true;
    }
    bool start_array(std::size_t) override { return deeper(); }
    bool end_array() override {
        --depth_;
        return true;
    }
    bool parse_error(std::size_t,
                     const std::string&,
                     const nlohmann::detail::exception& ex) override {
        // "[json.exception.parse_error.101] parse error at line 1, column 9: syntax error ..."
        std::string what = ex.what();
        const std::size_t at = what.find("parse error");
        problem = "not valid JSON: " + (at == std::string::npos ? what : what.substr(at));
        return false;
    }

private:
    bool deeper() {
        if (++depth_ > kMaxJsonDepth) {
            problem = "nested more than " + std::to_string(kMaxJsonDepth) + " levels deep";
            return false;
        }
        return true;
    }
    std::vector<std::set<std::string>> keys_;
    int depth_ = 0;
};

}  // namespace

Result<void> checkJsonText(std::string_view text, const std::filesystem::path& source) {
    StrictChecker checker;
    const bool ok = nlohmann::json::sax_parse(text.begin(), text.end(), &checker,
                                              nlohmann::json::input_format_t::json,
                                              /*strict=*/true);
    if (ok)
        return {};
    return makeError(ErrorCode::InvalidFormat,
                     checker.problem.empty() ? "not valid JSON" : checker.problem, source);
}

Result<std::string> readJsonFile(const std::filesystem::path& path,
                                 const std::string& what,
                                 std::uint64_t maxBytes) {
    LUCENT_ASSIGN_OR_RETURN(std::string text, readTextFile(path, what, maxBytes));
    LUCENT_TRY(checkJsonText(text, path));
    return text;
}

}  // namespace lucent
