// Stacks of 2D image slices (JPG/PNG/BMP/TIFF, 8 or 16 bit; RGB converted to luminance),
// in natural numeric file order, with user-given spacing and orientation.
#pragma once

#include <lucent/core/math.h>
#include <lucent/core/result.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/volume.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace lucent::io {

// True if the file's magic number is PNG, JPEG, BMP or TIFF.
bool isSliceImageFile(const std::filesystem::path& path);

// "img9" < "img10": digit runs compare by value.
bool naturalLess(const std::string& a, const std::string& b);

// The slice files of a directory or glob pattern ("dir/img*.jpg"), in natural order.
Result<std::vector<std::filesystem::path>> listStackFiles(const std::filesystem::path& dirOrGlob);

Result<Volume> readImageStack(const std::filesystem::path& dirOrGlob,
                              const ReadOptions& options = {});

// One decoded slice: gray samples, row 0 first (the top row of the picture), column 0 first.
// 8-bit images hold one byte per pixel; 16-bit images hold one host-order std::uint16_t per
// pixel (2 bytes), exactly the layout of one k-slice of a uint8 or uint16 Volume.
struct SliceImage {
    std::int64_t width = 0;
    std::int64_t height = 0;
    int bitsPerSample = 8;  // 8 or 16
    std::vector<std::byte> pixels;

    std::size_t bytesPerPixel() const { return bitsPerSample == 16 ? 2 : 1; }
};

// Decodes one PNG, JPEG, BMP or TIFF image held in memory (format from the magic number).
// RGB(A) becomes Rec. 601 luma, gray+alpha keeps the gray. Images whose decoded size would
// exceed maxBytes fail with TooLarge before anything that size is allocated.
// nameForMessages is only used as Error::path.
Result<SliceImage> decodeSliceImage(std::span<const std::byte> data,
                                    const std::filesystem::path& nameForMessages,
                                    std::uint64_t maxBytes = kDefaultMaxVolumeBytes);

// The direction matrix (columns = LPS unit directions of the column, row and file axes) for a
// three-letter stack orientation such as "LPS" or "PIL"; InvalidArgument if a letter is not
// one of L/R/P/A/S/I or a patient axis is used twice.
Result<Mat3> stackDirectionFromCode(const std::string& code);

}  // namespace lucent::io
