// The mouse wheel over a scrollable column of controls: a slider, combo box or spin box
// changes with the wheel only once it has the keyboard focus (clicked or tabbed to); without
// focus the wheel scrolls the column, so scrolling past a control does not change it.
#pragma once

#include <QWidget>

namespace lucent::viewer {

// Every slider, combo box and spin box under root: Qt::StrongFocus (the wheel gives no
// focus) and an event filter that passes wheel events on unfocused ones to their parents.
// Call it once the controls exist.
void guardWheel(QWidget* root);

}  // namespace lucent::viewer
