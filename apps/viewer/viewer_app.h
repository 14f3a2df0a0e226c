// The lucent-view program: `lucent-view [INPUT] [--scene FILE] [--screenshot OUT.png] [--size
// WxH]`.
#pragma once

namespace lucent::viewer {

// Runs the viewer; with --screenshot it lays the window out (offscreen works), waits for the
// full-quality 3D frame, saves the window image and returns. Exit codes follow the CLI
// contract: 1 usage, 2 unreadable input, 4 internal error (e.g. the PNG cannot be written).
int runViewer(int argc, char** argv);

}  // namespace lucent::viewer
