// A DICOM buffer without preamble is walked in the byte order GDCM's ReadCompat guesses from
// its first element, so the structure check bounds the lengths GDCM will actually read.
#include <gtest/gtest.h>
#include <lucent/io/dicom.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <vector>

namespace lucent::io {
namespace {

// (0010,0100) LO of length 0, then (0010,0201) OB whose 4-byte length is 60 little endian but
// 0x3c000000 (1 GB) big endian. GDCM reads it big endian (a tag above 0xff with a VR);
// without the matching walk the read allocated 976 MB for these 80 bytes (measured).
std::vector<std::byte> bigEndianGuess() {
    std::string b = std::string("\x10\x00\x00\x01LO\x00\x00", 8) +
                    std::string("\x10\x00\x02\x01OB\x00\x00", 8) +
                    std::string("\x3c\x00\x00\x00", 4) + std::string(60, '\0');
    std::vector<std::byte> out(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) out[i] = std::byte(b[i]);
    return out;
}

TEST(DicomEncodingGuess, BigEndianGuessIsWalkedBigEndianAndRefusedWithoutAllocating) {
    const std::vector<std::byte> bytes = bigEndianGuess();
    // In a child, so its own peak RSS is measured (this process's maximum only grows).
    const pid_t pid = fork();
    if (pid == 0) {
        ReadOptions options;
        options.threads = 1;
        auto volume = readDicomBuffer(bytes, options, "guess.dcm");
        _exit(volume ? 0 : (volume.error().code == ErrorCode::Internal ? 4 : 2));
    }
    int status = 0;
    rusage usage{};
    ASSERT_EQ(wait4(pid, &status, 0, &usage), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 2);
    EXPECT_LT(usage.ru_maxrss, 200 * 1024) << "KiB";
}

}  // namespace
}  // namespace lucent::io
