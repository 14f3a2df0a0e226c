// Inputs that are not regular files or folders: `lucent info FIFO` used to block forever
// waiting for a writer, and a device as input could be read without end.
#include <gtest/gtest.h>
#include <lucent/io/open.h>
#include <support/test_support.h>
#include <sys/stat.h>

namespace lucent::io {
namespace {

TEST(InputKinds, AFifoIsRefusedWithoutWaitingForAWriter) {
    test::TempDir dir;
    const auto fifo = dir / "volume.nii";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const auto volume = open(fifo);
    ASSERT_FALSE(volume);
    EXPECT_EQ(volume.error().code, ErrorCode::InvalidFormat);
    EXPECT_NE(volume.error().message.find("a FIFO"), std::string::npos) << volume.error().message;
}

TEST(InputKinds, ADeviceIsRefused) {
    for (const char* device : {"/dev/zero", "/dev/null"}) {
        const auto volume = open(device, ReadOptions{});
        ASSERT_FALSE(volume) << device;
        EXPECT_NE(volume.error().message.find("a device"), std::string::npos)
            << volume.error().message;
    }
}

}  // namespace
}  // namespace lucent::io
