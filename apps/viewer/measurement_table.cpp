#include "measurement_table.h"

#include <QButtonGroup>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QToolButton>
#include <QVBoxLayout>

namespace lucent::viewer {

MeasurementTable::MeasurementTable(QWidget* parent) : QGroupBox("Measure", parent) {
    auto* layout = new QVBoxLayout(this);
    auto* toolRow = new QHBoxLayout();
    toolRow->setSpacing(1);
    auto* group = new QButtonGroup(this);
    group->setExclusive(true);
    const std::pair<MeasureTool, const char*> tools[] = {
        {MeasureTool::Crosshair, "Cross"}, {MeasureTool::Ruler, "Ruler"},
        {MeasureTool::Angle, "Angle"},     {MeasureTool::Rectangle, "Rect"},
        {MeasureTool::Ellipse, "Ellipse"},
    };
    for (const auto& [tool, text] : tools) {
        auto* b = new QToolButton(this);
        b->setText(text);
        b->setCheckable(true);
        b->setFocusPolicy(Qt::NoFocus);
        // Shared out over the row: the five do not widen the side column.
        b->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
        b->setMinimumWidth(30);
        b->setToolTip(tool == MeasureTool::Crosshair ? "left click moves the crosshair"
                      : tool == MeasureTool::Angle
                          ? "angle: click the first point, the vertex, the last point"
                          : QString("%1: drag in a slice view").arg(toString(tool)));
        group->addButton(b);
        toolRow->addWidget(b);
        tools_[tool] = b;
        QObject::connect(b, &QToolButton::clicked, this, [this, tool = tool] {
            if (onTool)
                onTool(tool);
        });
    }
    tools_[MeasureTool::Crosshair]->setChecked(true);
    layout->addLayout(toolRow);
    table_ = new QTableWidget(0, 3, this);
    table_->setHorizontalHeaderLabels({"#", "Kind", "Value"});
    table_->verticalHeader()->hide();
    table_->horizontalHeader()->setStretchLastSection(true);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setSelectionMode(QAbstractItemView::SingleSelection);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->setWordWrap(true);
    table_->setMinimumHeight(110);
    table_->setColumnWidth(0, 26);
    table_->setColumnWidth(1, 62);
    layout->addWidget(table_);
    auto* buttons = new QHBoxLayout();
    delete_ = new QPushButton("Delete", this);
    clear_ = new QPushButton("Clear", this);
    export_ = new QPushButton("Export...", this);
    export_->setToolTip("write the measurements as CSV or JSON");
    for (auto* b : {delete_, clear_, export_}) {
        b->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
        b->setMinimumWidth(40);
        buttons->addWidget(b);
    }
    layout->addLayout(buttons);
    QObject::connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
        if (onSelected)
            onSelected(selectedRow());
    });
    QObject::connect(delete_, &QPushButton::clicked, this, [this] {
        if (onDelete && selectedRow() >= 0)
            onDelete(selectedRow());
    });
    QObject::connect(clear_, &QPushButton::clicked, this, [this] {
        if (onClear)
            onClear();
    });
    QObject::connect(export_, &QPushButton::clicked, this, [this] {
        if (onExport)
            onExport();
    });
}

int MeasurementTable::selectedRow() const {
    const auto rows = table_->selectionModel()->selectedRows();
    return rows.isEmpty() ? -1 : rows.front().row();
}

void MeasurementTable::setTool(MeasureTool tool) {
    tools_.at(tool)->setChecked(true);
}

void MeasurementTable::setItems(const std::vector<MeasuredItem>& items) {
    const QSignalBlocker block(table_);
    table_->setRowCount(int(items.size()));
    for (int row = 0; row < int(items.size()); ++row) {
        const auto& m = items[std::size_t(row)].measurement;
        const QString value = QString::fromStdString(valueText(items[std::size_t(row)]));
        table_->setItem(row, 0, new QTableWidgetItem(QString::number(row + 1)));
        table_->setItem(row, 1,
                        new QTableWidgetItem(QString("%1 (%2)")
                                                 .arg(QString::fromStdString(m.kind))
                                                 .arg(QString::fromStdString(m.view).left(3))));
        auto* valueItem = new QTableWidgetItem(value);
        valueItem->setToolTip(value);
        table_->setItem(row, 2, valueItem);
    }
    table_->resizeRowsToContents();
}

}  // namespace lucent::viewer
