// Side-by-side peer for `lucent bench surface`: vtkFlyingEdges3D on the same volume.
//
//   vtk_surface INPUT.(mha|mhd|nii|nii.gz) --iso HU [--repeat N] [--threads N] [--mesh
//   OUT.(stl|ply)]
//
// Prints one JSON object {median_ms, min_ms, max_ms, triangles, points}. With --mesh it also
// reads a mesh written by `lucent surface` back with VTK's own STL/PLY reader and reports its
// counts ("mesh_triangles", "mesh_points"), which shows the file opens in another tool.
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkMetaImageReader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkPLYReader.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkSTLReader.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "bench_util.h"

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

int usage() {
    std::fprintf(stderr,
                 "usage: vtk_surface INPUT.(mha|mhd|nii|nii.gz) --iso V [--repeat N] [--threads N] "
                 "[--mesh OUT.(stl|ply)]\n");
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2)
        return usage();
    std::string input = argv[1], mesh;
    double iso = 0;
    bool haveIso = false;
    int repeat = 5, threads = 0;
    for (int a = 2; a < argc; ++a) {
        const std::string arg = argv[a];
        if (a + 1 >= argc)
            return usage();
        if (arg == "--iso") {
            iso = std::atof(argv[++a]);
            haveIso = true;
        } else if (arg == "--repeat") {
            repeat = std::max(1, std::atoi(argv[++a]));
        } else if (arg == "--threads") {
            threads = std::atoi(argv[++a]);
        } else if (arg == "--mesh") {
            mesh = argv[++a];
        } else {
            return usage();
        }
    }
    if (!haveIso)
        return usage();
    if (threads > 0)
        vtkSMPTools::Initialize(threads);

    vtkSmartPointer<vtkImageData> image;
    if (endsWith(input, ".mha") || endsWith(input, ".mhd")) {
        auto reader = vtkSmartPointer<vtkMetaImageReader>::New();
        reader->SetFileName(input.c_str());
        reader->Update();
        image = reader->GetOutput();
    } else if (endsWith(input, ".nii") || endsWith(input, ".nii.gz")) {
        auto reader = vtkSmartPointer<vtkNIFTIImageReader>::New();
        reader->SetFileName(input.c_str());
        reader->Update();
        image = reader->GetOutput();
    } else {
        return usage();
    }
    if (!image || image->GetNumberOfPoints() == 0) {
        std::fprintf(stderr, "vtk_surface: could not read %s\n", input.c_str());
        return 2;
    }

    auto fe = vtkSmartPointer<vtkFlyingEdges3D>::New();
    fe->SetInputData(image);
    fe->SetValue(0, iso);
    fe->ComputeNormalsOn();
    fe->ComputeGradientsOff();
    fe->ComputeScalarsOff();
    std::vector<double> ms, cpuMs;
    vtkIdType triangles = 0, points = 0;
    for (int r = 0; r < repeat; ++r) {
        fe->Modified();
        const double start = bench::nowMs(), cpuStart = bench::processCpuMs();
        fe->Update();
        ms.push_back(bench::nowMs() - start);
        cpuMs.push_back(bench::processCpuMs() - cpuStart);
        triangles = fe->GetOutput()->GetNumberOfPolys();
        points = fe->GetOutput()->GetNumberOfPoints();
    }
    const bench::Stats wall = bench::summarize(ms);
    const double cpuMedian = bench::summarize(cpuMs).medianMs;
    std::printf(
        "{\"benchmark\": \"vtkFlyingEdges3D\", \"input\": \"%s\", \"iso\": %g, \"repeat\": %d, "
        "\"threads\": %d, \"median_ms\": %.3f, \"min_ms\": %.3f, \"max_ms\": %.3f, \"triangles\": "
        "%lld, "
        "\"points\": %lld, \"cpu_median_ms\": %.3f",
        input.c_str(), iso, repeat, vtkSMPTools::GetEstimatedNumberOfThreads(), wall.medianMs,
        wall.minMs, wall.maxMs, static_cast<long long>(triangles), static_cast<long long>(points),
        cpuMedian);
    if (!mesh.empty()) {
        vtkSmartPointer<vtkPolyData> poly;
        if (endsWith(mesh, ".stl")) {
            auto reader = vtkSmartPointer<vtkSTLReader>::New();
            reader->SetFileName(mesh.c_str());
            reader->Update();
            poly = reader->GetOutput();
        } else if (endsWith(mesh, ".ply")) {
            auto reader = vtkSmartPointer<vtkPLYReader>::New();
            reader->SetFileName(mesh.c_str());
            reader->Update();
            poly = reader->GetOutput();
        }
        std::printf(", \"mesh\": \"%s\", \"mesh_triangles\": %lld, \"mesh_points\": %lld",
                    mesh.c_str(), static_cast<long long>(poly ? poly->GetNumberOfPolys() : 0),
                    static_cast<long long>(poly ? poly->GetNumberOfPoints() : 0));
    }
    std::printf("}\n");
    return 0;
}
