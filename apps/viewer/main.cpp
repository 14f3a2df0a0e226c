// lucent-view: the Qt 6 viewer (`lucent view` runs it). Everything lives in lucent_viewer.
#include "viewer_app.h"

int main(int argc, char** argv) {
    return lucent::viewer::runViewer(argc, argv);
}
