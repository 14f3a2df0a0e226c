// VTK side of `lucent bench load`: times vtkDICOMImageReader on a DICOM folder.
// Usage: vtk_load DICOM_DIR [--repeat N]
#include <vtkDICOMImageReader.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>

#include "bench_util.h"

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: vtk_load DICOM_DIR [--repeat N]\n");
        return 1;
    }
    int repeat = 5;
    for (int a = 2; a + 1 < argc; ++a) {
        if (std::strcmp(argv[a], "--repeat") == 0)
            repeat = std::stoi(argv[a + 1]);
    }
    std::vector<double> times;
    double volumeMb = 0, peakMb = 0, baselineMb = 0;
    int dims[3] = {0, 0, 0};
    for (int r = 0; r < repeat; ++r) {
        bench::resetPeakRss();
        baselineMb = bench::peakRssMb();
        const double t0 = bench::nowMs();
        vtkNew<vtkDICOMImageReader> reader;
        reader->SetDirectoryName(argv[1]);
        reader->Update();
        times.push_back(bench::nowMs() - t0);
        vtkImageData* image = reader->GetOutput();
        image->GetDimensions(dims);
        volumeMb = double(image->GetScalarSize()) * dims[0] * dims[1] * dims[2] / (1024.0 * 1024.0);
        peakMb = std::max(peakMb, bench::peakRssMb());
    }
    const bench::Stats s = bench::summarize(times);
    nlohmann::json j = {
        {"benchmark", "load"},
        {"reader", "vtkDICOMImageReader"},
        {"input", argv[1]},
        {"dims", {dims[0], dims[1], dims[2]}},
        {"repeat", repeat},
        {"median_ms", s.medianMs},
        {"min_ms", s.minMs},
        {"max_ms", s.maxMs},
        {"volume_mb", volumeMb},
        {"mb_per_second", volumeMb / (s.medianMs / 1000.0)},
        {"peak_rss_mb", peakMb},
        {"peak_over_volume", volumeMb > 0 ? (peakMb - baselineMb) / volumeMb : 0.0}};
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
}
