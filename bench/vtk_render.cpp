// VTK side of `lucent bench render`: vtkFixedPointVolumeRayCastMapper on the same volume,
// transfer function (Lucent's JSON format), sample distance, shading and image size, over a
// turntable of views around the vertical axis. Run under `xvfb-run -a`.
// Usage: vtk_render VOLUME(.mha|.mhd|.nii|.nii.gz|DICOM dir) --tf TF.json [--size N] [--frames N]
//        [--sample-distance MM] [--mode composite|mip] [--no-shade] [--save FIRST.png]
//        [--camera PX,PY,PZ,FX,FY,FZ,UX,UY,UZ,ANGLE]
#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkDICOMImageReader.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkMetaImageReader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "bench_util.h"

namespace {

struct Args {
    std::string input, tf, save, mode = "composite";
    int size = 512, frames = 36;
    double sampleDistance = 0;  // 0 = half the smallest spacing, as Lucent's default
    bool shade = true;
    // --camera: position, focal point, view up (world mm) and view angle (degrees) of the first
    // view, e.g. the "camera" of `lucent bench render --json`; without it VTK frames the volume
    // itself (ResetCamera: its bounding sphere, farther away than Lucent's fit).
    std::vector<double> camera;
};

std::vector<double> parseNumbers(const std::string& text) {
    std::vector<double> v;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');) v.push_back(std::stod(item));
    return v;
}

bool parse(int argc, char** argv, Args& a) {
    if (argc < 2)
        return false;
    a.input = argv[1];
    for (int i = 2; i < argc; ++i) {
        std::string k = argv[i];
        auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
        if (k == "--tf")
            a.tf = next();
        else if (k == "--size")
            a.size = std::stoi(next());
        else if (k == "--frames")
            a.frames = std::stoi(next());
        else if (k == "--sample-distance")
            a.sampleDistance = std::stod(next());
        else if (k == "--mode")
            a.mode = next();
        else if (k == "--no-shade")
            a.shade = false;
        else if (k == "--save")
            a.save = next();
        else if (k == "--camera")
            a.camera = parseNumbers(next());
        else
            return false;
    }
    if (!a.camera.empty() && a.camera.size() != 10)
        return false;
    return !a.tf.empty() || a.mode == "mip";
}

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

vtkSmartPointer<vtkImageData> readVolume(const std::string& path) {
    namespace fs = std::filesystem;
    vtkSmartPointer<vtkImageData> image;
    if (fs::is_directory(path)) {
        vtkNew<vtkDICOMImageReader> r;
        r->SetDirectoryName(path.c_str());
        r->Update();
        image = r->GetOutput();
    } else if (endsWith(path, ".nii") || endsWith(path, ".nii.gz")) {
        vtkNew<vtkNIFTIImageReader> r;
        r->SetFileName(path.c_str());
        r->Update();
        image = r->GetOutput();
    } else {
        vtkNew<vtkMetaImageReader> r;
        r->SetFileName(path.c_str());
        r->Update();
        image = r->GetOutput();
    }
    return image;
}

}  // namespace

int main(int argc, char** argv) {
    Args a;
    if (!parse(argc, argv, a)) {
        std::fprintf(
            stderr,
            "usage: vtk_render VOLUME --tf TF.json [--size N] [--frames N] [--sample-distance MM] "
            "[--mode composite|mip] [--no-shade] [--save PNG]\n"
            "       [--camera PX,PY,PZ,FX,FY,FZ,UX,UY,UZ,ANGLE]\n");
        return 1;
    }
    vtkSmartPointer<vtkImageData> image = readVolume(a.input);
    double spacing[3];
    image->GetSpacing(spacing);
    const double step = a.sampleDistance > 0 ? a.sampleDistance
                                             : 0.5 * std::min({spacing[0], spacing[1], spacing[2]});

    vtkNew<vtkPiecewiseFunction> opacity;
    vtkNew<vtkColorTransferFunction> color;
    vtkNew<vtkVolumeProperty> property;
    double referenceStep = 1.0;
    if (!a.tf.empty()) {
        std::ifstream in(a.tf);
        std::stringstream text;
        text << in.rdbuf();
        const auto j = nlohmann::json::parse(text.str());
        for (const auto& p : j.at("scalarOpacity"))
            opacity->AddPoint(p[0].get<double>(), p[1].get<double>());
        for (const auto& c : j.at("color")) {
            color->AddRGBPoint(c[0].get<double>(), c[1].get<double>(), c[2].get<double>(),
                               c[3].get<double>());
        }
        referenceStep = j.value("referenceStepMm", 1.0);
        if (j.contains("shading")) {
            const auto& s = j["shading"];
            property->SetAmbient(s.value("ambient", 0.15));
            property->SetDiffuse(s.value("diffuse", 0.75));
            property->SetSpecular(s.value("specular", 0.25));
            property->SetSpecularPower(s.value("specularPower", 20.0));
        }
    }
    property->SetScalarOpacity(opacity);
    property->SetColor(color);
    property->SetScalarOpacityUnitDistance(referenceStep);
    property->SetInterpolationTypeToLinear();
    property->SetShade(a.shade && a.mode == "composite" ? 1 : 0);

    vtkNew<vtkFixedPointVolumeRayCastMapper> mapper;
    mapper->SetInputData(image);
    mapper->SetAutoAdjustSampleDistances(0);
    mapper->SetSampleDistance(static_cast<float>(step));
    mapper->SetImageSampleDistance(1.0f);
    if (a.mode == "mip")
        mapper->SetBlendModeToMaximumIntensity();

    vtkNew<vtkVolume> volume;
    volume->SetMapper(mapper);
    volume->SetProperty(property);
    vtkNew<vtkRenderer> renderer;
    renderer->AddVolume(volume);
    renderer->SetBackground(0, 0, 0);
    vtkNew<vtkRenderWindow> window;
    window->SetOffScreenRendering(1);
    window->AddRenderer(renderer);
    window->SetSize(a.size, a.size);

    // Anterior view (camera in front of the face, LPS -y), superior up, 30 degree view angle.
    double bounds[6];
    image->GetBounds(bounds);
    const double centre[3] = {(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2,
                              (bounds[4] + bounds[5]) / 2};
    vtkCamera* camera = renderer->GetActiveCamera();
    if (a.camera.empty()) {
        camera->SetFocalPoint(centre);
        camera->SetPosition(centre[0], centre[1] - 1000, centre[2]);
        camera->SetViewUp(0, 0, 1);
        camera->SetViewAngle(30);
        renderer->ResetCamera();
    } else {
        const auto& c = a.camera;
        camera->SetPosition(c[0], c[1], c[2]);
        camera->SetFocalPoint(c[3], c[4], c[5]);
        camera->SetViewUp(c[6], c[7], c[8]);
        camera->SetViewAngle(c[9]);
        renderer->ResetCameraClippingRange();
    }

    window->Render();  // warm-up: builds the mapper's internal tables
    if (!a.save.empty()) {
        vtkNew<vtkWindowToImageFilter> grab;
        grab->SetInput(window);
        grab->Update();
        vtkNew<vtkPNGWriter> png;
        png->SetFileName(a.save.c_str());
        png->SetInputConnection(grab->GetOutputPort());
        png->Write();
    }
    bench::resetPeakRss();
    std::vector<double> times, cpuTimes;
    for (int f = 0; f < a.frames; ++f) {
        camera->Azimuth(360.0 / a.frames);
        renderer->ResetCameraClippingRange();  // the near and far planes around the volume
        const double t0 = bench::nowMs(), cpu0 = bench::processCpuMs();
        window->Render();
        times.push_back(bench::nowMs() - t0);
        cpuTimes.push_back(bench::processCpuMs() - cpu0);
    }
    const bench::Stats s = bench::summarize(times);
    // Process CPU time per frame (all threads), as `lucent bench render`'s cpu_median_ms:
    // steadier than wall time on a loaded machine.
    const bench::Stats cpu = bench::summarize(cpuTimes);
    int dims[3];
    image->GetDimensions(dims);
    nlohmann::json j = {{"benchmark", "render"},
                        {"renderer", "vtkFixedPointVolumeRayCastMapper"},
                        {"input", a.input},
                        {"dims", {dims[0], dims[1], dims[2]}},
                        {"mode", a.mode},
                        {"shade", a.shade},
                        {"size", a.size},
                        {"frames", a.frames},
                        {"sample_distance_mm", step},
                        {"median_ms", s.medianMs},
                        {"cpu_median_ms", cpu.medianMs},
                        {"min_ms", s.minMs},
                        {"max_ms", s.maxMs},
                        {"peak_rss_mb", bench::peakRssMb()}};
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
}
