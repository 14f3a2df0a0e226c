// The command-line forms of `lucent render`'s values ("WxH", "x0,x1,...", "R,G,B") and the
// checks whose messages name a flag. The library takes typed values (render::RenderOptions);
// turning text into them, and saying which flag was wrong, is the CLI's.
#pragma once

#include <lucent/core/result.h>
#include <lucent/render/render_options.h>
#include <lucent/volume/volume.h>

#include <array>
#include <string_view>
#include <utility>
#include <vector>

namespace lucent::cli {

Result<std::pair<int, int>> parseSize(std::string_view text);  // "WxH", 1..16384 a side
Result<std::vector<double>> parseNumberList(std::string_view text,
                                            std::string_view option);  // "a,b,..."
// "R,G,B": 0..1, or 0..255 when any component is above 1.
Result<std::array<double, 3>> parseBackground(std::string_view text);
Result<render::CropBox> parseCrop(std::string_view text);  // "x0,x1,y0,y1,z0,z1"
// "px,py,pz,nx,ny,nz": a point and the normal of the kept side, world mm.
Result<render::ClipPlane> parseClipPlane(std::string_view text);
Result<render::RenderMode> parseMode(std::string_view text);    // --mode
Result<render::StandardView> parseView(std::string_view text);  // --view

// The camera, shading and shift values of `options`, each refused with its flag's name (the
// library refuses them too, without naming flags).
Result<void> checkRenderFlags(const render::RenderOptions& options);
// --sample-distance against the volume: at most render::kMaxSamplesPerRay samples across its
// diagonal, and no longer than the diagonal.
Result<void> checkSampleDistance(const Volume& volume, const render::RenderOptions& options);

}  // namespace lucent::cli
