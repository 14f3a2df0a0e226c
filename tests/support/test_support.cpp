#include <gtest/gtest.h>
#include <support/test_support.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>

namespace lucent::test {

namespace fs = std::filesystem;

std::optional<fs::path> sharedDataDir() {
    const char* env = std::getenv("LUCENT_DATA_DIR");
    fs::path dir = env && *env ? fs::path(env) : fs::path(LUCENT_DEFAULT_DATA_DIR);
    std::error_code ec;
    if (fs::is_directory(dir, ec))
        return fs::weakly_canonical(dir, ec);
    return std::nullopt;
}

std::optional<fs::path> sharedData(const std::string& relative) {
    auto dir = sharedDataDir();
    if (!dir)
        return std::nullopt;
    fs::path p = *dir / relative;
    std::error_code ec;
    if (!fs::exists(p, ec))
        return std::nullopt;
    return p;
}

fs::path sourceDir() {
    return fs::path(LUCENT_SOURCE_DIR);
}

TempDir::TempDir() {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() /
            ("lucent-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
}

TempDir::~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
}

}  // namespace lucent::test
