// ViewerWindow's layouts (2x2, 1x3, 3D only, one slice) and maximising a view within them.
#include <QGridLayout>
#include <QMenu>

#include "viewer_window.h"

namespace lucent::viewer {

namespace {
constexpr int kRows = 3, kColumns = 2;  // the largest grid a layout uses (1x3)
}

void ViewerWindow::buildLayoutMenu(QMenu* view) {
    auto* menu = view->addMenu("&Layout");
    const struct {
        const char* text;
        ViewLayout layout;
        Qt::Key key;
    } entries[] = {
        {"&2x2 grid", ViewLayout::Grid2x2, Qt::Key_1},
        {"&1x3: 3D and the three slices", ViewLayout::OneByThree, Qt::Key_2},
        {"3D &only", ViewLayout::Only3d, Qt::Key_3},
        {"One &slice", ViewLayout::OneSlice, Qt::Key_4},
    };
    for (const auto& e : entries) {
        menu->addAction(e.text, QKeySequence(Qt::CTRL | e.key), this,
                        [this, layout = e.layout] { setViewLayout(layout); });
    }
    // One slice: which one (the axial one by default).
    for (auto* v : {axial_, coronal_, sagittal_}) {
        menu->addAction(QString("One slice: %1").arg(viewName(v->orientation())), this,
                        [this, v] { setViewLayout(ViewLayout::OneSlice, v); });
    }
}

void ViewerWindow::placeViews() {
    QWidget* cells[] = {renderHost_, axial_, coronal_, sagittal_};
    for (QWidget* w : cells) grid_->removeWidget(w);
    if (layout_ == ViewLayout::OneByThree) {
        grid_->addWidget(renderHost_, 0, 0, 3, 1);
        grid_->addWidget(axial_, 0, 1);
        grid_->addWidget(coronal_, 1, 1);
        grid_->addWidget(sagittal_, 2, 1);
    } else {
        grid_->addWidget(renderHost_, 0, 0);
        grid_->addWidget(axial_, 0, 1);
        grid_->addWidget(coronal_, 1, 0);
        grid_->addWidget(sagittal_, 1, 1);
    }
}

void ViewerWindow::setViewLayout(ViewLayout layout, SliceView* slice) {
    layout_ = layout;
    if (slice)
        oneSlice_ = slice;
    if (!oneSlice_)
        oneSlice_ = axial_;
    placeViews();
    toggleMaximised(nullptr);  // shows the layout's views
}

void ViewerWindow::toggleMaximised(QWidget* view) {
    // The single-view layouts are a permanent maximise; restoring returns to that view.
    QWidget* fixed = layout_ == ViewLayout::Only3d     ? static_cast<QWidget*>(render_)
                     : layout_ == ViewLayout::OneSlice ? static_cast<QWidget*>(oneSlice_)
                                                       : nullptr;
    const bool restore = view == nullptr || maximised_ == view;
    maximised_ = restore ? nullptr : view;
    QWidget* shown = maximised_ ? maximised_ : fixed;
    int row = 0, column = 0, rowSpan = kRows, columnSpan = kColumns;
    for (QWidget* w : std::initializer_list<QWidget*>{render_, axial_, coronal_, sagittal_}) {
        gridCell(w)->setVisible(!shown || w == shown);
        if (w == shown) {
            grid_->getItemPosition(grid_->indexOf(gridCell(w)), &row, &column, &rowSpan,
                                   &columnSpan);
        }
    }
    // An empty row or column keeps its stretch: only the shown view's keep theirs. The 1x3
    // layout gives the 3D column twice the slices' width.
    const int rows = layout_ == ViewLayout::OneByThree ? 3 : 2;
    for (int i = 0; i < kRows; ++i) {
        const bool used = i < rows && (!shown || (i >= row && i < row + rowSpan));
        grid_->setRowStretch(i, used ? 1 : 0);
    }
    for (int i = 0; i < kColumns; ++i) {
        const bool used = !shown || (i >= column && i < column + columnSpan);
        const int weight = layout_ == ViewLayout::OneByThree && i == 0 && !shown ? 2 : 1;
        grid_->setColumnStretch(i, used ? weight : 0);
    }
    if (maximised_)
        maximised_->setFocus();  // F11 again restores
}

}  // namespace lucent::viewer
