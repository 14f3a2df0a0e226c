#include <gif_lib.h>
#include <lucent/io/file_util.h>
#include <lucent/io/gif_writer.h>

#include <string>
#include <vector>

namespace lucent::io {

// giflib's sequential encoder, writing into memory so that the file appears only when whole.
struct GifAnimation::Encoder {
    std::vector<std::byte> bytes;
    GifFileType* gif = nullptr;
    int openError = 0;

    Encoder() { gif = EGifOpen(this, &Encoder::append, &openError); }
    ~Encoder() { close(); }

    static int append(GifFileType* file, const GifByteType* data, int length) {
        auto* self = static_cast<Encoder*>(file->UserData);
        const auto* from = reinterpret_cast<const std::byte*>(data);
        self->bytes.insert(self->bytes.end(), from, from + length);
        return length;
    }

    // Returns giflib's error code of the close (0 on success).
    int close() {
        int error = 0;
        if (gif && EGifCloseFile(gif, &error) == GIF_OK)
            error = 0;
        gif = nullptr;
        return error;
    }
};

namespace {

Error gifError(const char* what, int code, const std::filesystem::path& path = {}) {
    const char* why = GifErrorString(code);
    return makeError(ErrorCode::Internal, std::string(what) + ": " + (why ? why : "giflib error"),
                     path);
}

}  // namespace

GifAnimation::GifAnimation(int width, int height, int delayCentiseconds)
    : encoder_(std::make_unique<Encoder>()),
      width_(width),
      height_(height),
      delay_(delayCentiseconds) {}

GifAnimation::~GifAnimation() = default;

Result<void> GifAnimation::addFrame(std::span<const std::uint8_t> rgba) {
    if (width_ <= 0 || height_ <= 0 || width_ > 65535 || height_ > 65535 ||
        rgba.size() != std::size_t(width_) * std::size_t(height_) * 4) {
        return makeError(ErrorCode::InvalidArgument,
                         "GIF frame size does not match its pixel buffer");
    }
    GifFileType* gif = encoder_->gif;
    if (!gif)
        return gifError("cannot start the GIF encoder", encoder_->openError);
    if (frames_ == 0) {
        EGifSetGifVersion(gif, true);  // GIF89a: frame delays and looping
        if (EGifPutScreenDesc(gif, width_, height_, 8, 0, nullptr) == GIF_ERROR) {
            return gifError("cannot write the GIF header", gif->Error);
        }
        // The NETSCAPE2.0 application extension: loop forever (count 0).
        static const GifByteType kNetscape[] = {'N', 'E', 'T', 'S', 'C', 'A',
                                                'P', 'E', '2', '.', '0'};
        static const GifByteType kLoopForever[] = {1, 0, 0};
        if (EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
            EGifPutExtensionBlock(gif, sizeof kNetscape, kNetscape) == GIF_ERROR ||
            EGifPutExtensionBlock(gif, sizeof kLoopForever, kLoopForever) == GIF_ERROR ||
            EGifPutExtensionTrailer(gif) == GIF_ERROR) {
            return gifError("cannot write the GIF loop extension", gif->Error);
        }
    }
    // Flatten over black into planes, then reduce to at most 256 colours.
    const std::size_t n = std::size_t(width_) * std::size_t(height_);
    std::vector<GifByteType> r(n), g(n), b(n), indices(n);
    for (std::size_t i = 0; i < n; ++i) {
        const unsigned a = rgba[4 * i + 3];
        r[i] = GifByteType((rgba[4 * i] * a + 127) / 255);
        g[i] = GifByteType((rgba[4 * i + 1] * a + 127) / 255);
        b[i] = GifByteType((rgba[4 * i + 2] * a + 127) / 255);
    }
    int colours = 256;
    std::vector<GifColorType> palette(256);
    if (GifQuantizeBuffer(unsigned(width_), unsigned(height_), &colours, r.data(), g.data(),
                          b.data(), indices.data(), palette.data()) == GIF_ERROR) {
        return makeError(ErrorCode::Internal, "cannot reduce a GIF frame to 256 colours");
    }
    ColorMapObject* map = GifMakeMapObject(256, palette.data());
    if (!map)
        return makeError(ErrorCode::Internal, "cannot allocate a GIF colour map");
    GraphicsControlBlock timing{};
    timing.DisposalMode = DISPOSE_DO_NOT;
    timing.DelayTime = delay_;
    timing.TransparentColor = NO_TRANSPARENT_COLOR;
    GifByteType control[4];
    EGifGCBToExtension(&timing, control);
    bool ok = EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, sizeof control, control) != GIF_ERROR &&
              EGifPutImageDesc(gif, 0, 0, width_, height_, false, map) != GIF_ERROR;
    for (int y = 0; ok && y < height_; ++y) {
        ok = EGifPutLine(gif, indices.data() + std::size_t(y) * std::size_t(width_), width_) !=
             GIF_ERROR;
    }
    GifFreeMapObject(map);
    if (!ok)
        return gifError("cannot encode a GIF frame", gif->Error);
    ++frames_;
    return {};
}

Result<void> GifAnimation::write(const std::filesystem::path& path) {
    if (frames_ == 0)
        return makeError(ErrorCode::InvalidArgument, "a GIF needs at least one frame", path);
    if (const int error = encoder_->close(); error != 0)
        return gifError("cannot finish the GIF", error, path);
    return writeFileAtomically(path, encoder_->bytes);
}

}  // namespace lucent::io
