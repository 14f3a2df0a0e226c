// Side-by-side peer for `lucent bench slice`: times vtkImageReslice (VTK 9.1) on the same
// oblique 512x512 plane with linear interpolation and prints one JSON object.
//
//   vtk_slice INPUT.mha [--normal X,Y,Z] [--point X,Y,Z] [--size N] [--pixel-spacing MM]
//             [--repeat N] [--threads N] [--cubic|--nearest]
//   vtk_slice --synthetic 512,512,140 [...]   (int16 ramp-and-noise volume, spacing 0.45,0.45,1)
//
// The plane frame follows lucent::mpr::Plane::oblique: the normal is flipped to agree with the
// closest standard view (axial +z, coronal +y, sagittal -x), u is that view's u projected onto
// the plane, v = n x u, and the N x N image is centred on the point (default: the volume
// centre). Pixel spacing defaults to the smallest in-plane voxel spacing, as in lucent.
// Output scalars are float (as lucent's), background = the input's minimum. Only for volumes
// with identity direction (vtkImageReslice in 9.1 works in the image's origin/spacing frame).
#include <time.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkImageReslice.h>
#include <vtkMatrix4x4.h>
#include <vtkMetaImageReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_util.h"

namespace {

using V3 = std::array<double, 3>;

V3 sub(const V3& a, const V3& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
V3 scale(const V3& a, double s) {
    return {a[0] * s, a[1] * s, a[2] * s};
}
double dotp(const V3& a, const V3& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
V3 crossp(const V3& a, const V3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
V3 unit(const V3& a) {
    return scale(a, 1.0 / std::sqrt(dotp(a, a)));
}

bool parse3(const char* text, V3& out) {
    return std::sscanf(text, "%lf,%lf,%lf", &out[0], &out[1], &out[2]) == 3;
}

}  // namespace

int main(int argc, char** argv) {
    std::string input;
    V3 synthetic{0, 0, 0};
    V3 normal{0.3, 0.2, 1.0};
    V3 point{0, 0, 0};
    bool havePoint = false;
    int size = 512, repeat = 20, threads = 0;
    double pixelSpacing = 0;
    int interp = VTK_RESLICE_LINEAR;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        auto next = [&]() -> const char* {
            if (a + 1 >= argc) {
                std::fprintf(stderr, "vtk_slice: %s needs a value\n", arg.c_str());
                std::exit(1);
            }
            return argv[++a];
        };
        if (arg == "--normal") {
            if (!parse3(next(), normal))
                return 1;
        } else if (arg == "--point") {
            if (!parse3(next(), point))
                return 1;
            havePoint = true;
        } else if (arg == "--synthetic") {
            if (!parse3(next(), synthetic))
                return 1;
        } else if (arg == "--size") {
            size = std::atoi(next());
        } else if (arg == "--repeat") {
            repeat = std::atoi(next());
        } else if (arg == "--threads") {
            threads = std::atoi(next());
        } else if (arg == "--pixel-spacing") {
            pixelSpacing = std::atof(next());
        } else if (arg == "--cubic") {
            interp = VTK_RESLICE_CUBIC;
        } else if (arg == "--nearest") {
            interp = VTK_RESLICE_NEAREST;
        } else if (!arg.empty() && arg[0] != '-') {
            input = arg;
        } else {
            std::fprintf(stderr, "vtk_slice: unknown option %s\n", arg.c_str());
            return 1;
        }
    }
    if (size < 1 || repeat < 1)
        return 1;

    vtkNew<vtkMetaImageReader> reader;
    vtkSmartPointer<vtkImageData> image;
    if (!input.empty()) {
        reader->SetFileName(input.c_str());
        reader->Update();
        image = reader->GetOutput();
    } else if (synthetic[0] >= 1) {
        image = vtkSmartPointer<vtkImageData>::New();
        const int nx = int(synthetic[0]), ny = int(synthetic[1]), nz = int(synthetic[2]);
        image->SetDimensions(nx, ny, nz);
        image->SetSpacing(0.45, 0.45, 1.0);
        image->SetOrigin(-0.45 * (nx - 1) / 2, -0.45 * (ny - 1) / 2, -1.0 * (nz - 1) / 2);
        image->AllocateScalars(VTK_SHORT, 1);
        auto* p = static_cast<std::int16_t*>(image->GetScalarPointer());
        std::uint32_t state = 1;
        for (std::int64_t i = 0; i < std::int64_t(nx) * ny * nz; ++i) {
            state = state * 1664525u + 1013904223u;
            p[i] = std::int16_t(int(i % 2000) - 1000 + int(state >> 28));
        }
    } else {
        std::fprintf(stderr, "usage: vtk_slice INPUT.mha | --synthetic X,Y,Z [options]\n");
        return 1;
    }
    int dims[3];
    double spacing[3], origin[3], range[2];
    image->GetDimensions(dims);
    image->GetSpacing(spacing);
    image->GetOrigin(origin);
    image->GetPointData()->GetScalars()->GetRange(range);
    if (dims[0] < 1) {
        std::fprintf(stderr, "vtk_slice: could not read %s\n", input.c_str());
        return 2;
    }
    if (!havePoint) {
        for (int c = 0; c < 3; ++c) point[c] = origin[c] + spacing[c] * 0.5 * (dims[c] - 1);
    }

    // Frame as lucent::mpr::Plane::oblique.
    V3 n = unit(normal);
    V3 stdNormal{0, 0, 1}, stdU{1, 0, 0};
    if (std::abs(n[0]) > std::abs(n[1]) && std::abs(n[0]) > std::abs(n[2])) {
        stdNormal = {-1, 0, 0};
        stdU = {0, 1, 0};
    } else if (std::abs(n[1]) > std::abs(n[2])) {
        stdNormal = {0, 1, 0};
    }
    if (dotp(n, stdNormal) < 0)
        n = scale(n, -1);
    const V3 u = unit(sub(stdU, scale(n, dotp(stdU, n))));
    const V3 v = crossp(n, u);
    if (pixelSpacing <= 0) {
        // The smallest spacing of the two axes least aligned with the normal.
        int along = 0;
        for (int c = 1; c < 3; ++c) {
            if (std::abs(n[c]) > std::abs(n[along]))
                along = c;
        }
        pixelSpacing = 1e300;
        for (int c = 0; c < 3; ++c) {
            if (c != along)
                pixelSpacing = std::min(pixelSpacing, spacing[c]);
        }
    }

    vtkNew<vtkMatrix4x4> axes;
    for (int r = 0; r < 3; ++r) {
        axes->SetElement(r, 0, u[r]);
        axes->SetElement(r, 1, v[r]);
        axes->SetElement(r, 2, n[r]);
        axes->SetElement(r, 3, point[r]);
    }
    vtkNew<vtkImageReslice> reslice;
    reslice->SetInputData(image);
    reslice->SetResliceAxes(axes);
    reslice->SetOutputDimensionality(2);
    reslice->SetOutputSpacing(pixelSpacing, pixelSpacing, pixelSpacing);
    reslice->SetOutputOrigin(-0.5 * (size - 1) * pixelSpacing, -0.5 * (size - 1) * pixelSpacing, 0);
    reslice->SetOutputExtent(0, size - 1, 0, size - 1, 0, 0);
    reslice->SetInterpolationMode(interp);
    reslice->SetOutputScalarType(VTK_FLOAT);
    reslice->SetBackgroundLevel(range[0]);
    if (threads > 0)
        reslice->SetNumberOfThreads(threads);
    reslice->Update();  // warm-up

    std::vector<double> ms, cpuMs;
    for (int r = 0; r < repeat; ++r) {
        reslice->Modified();
        const double cpu0 = bench::processCpuMs();
        const auto t0 = std::chrono::steady_clock::now();
        reslice->Update();
        const auto t1 = std::chrono::steady_clock::now();
        cpuMs.push_back(bench::processCpuMs() - cpu0);
        ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    const bench::Stats wall = bench::summarize(ms), cpu = bench::summarize(cpuMs);
    // Mean over the output, to check both programs sample the same plane.
    double sum = 0;
    auto* out = static_cast<float*>(reslice->GetOutput()->GetScalarPointer());
    for (int i = 0; i < size * size; ++i) sum += out[i];
    std::printf(
        "{\"benchmark\": \"vtkImageReslice\", \"input\": \"%s\", \"width\": %d, \"height\": %d, "
        "\"pixel_spacing_mm\": %.6g, \"threads\": %d, \"repeat\": %d, \"median_ms\": %.4f, "
        "\"min_ms\": %.4f, \"max_ms\": %.4f, \"cpu_median_ms\": %.4f, \"cpu_min_ms\": %.4f, "
        "\"output_mean\": %.4f, \"peak_rss_mb\": %.1f}\n",
        input.empty() ? "synthetic" : input.c_str(), size, size, pixelSpacing,
        reslice->GetNumberOfThreads(), repeat, wall.medianMs, wall.minMs, wall.maxMs, cpu.medianMs,
        cpu.minMs, sum / (double(size) * size), bench::peakRssMb());
    return 0;
}
