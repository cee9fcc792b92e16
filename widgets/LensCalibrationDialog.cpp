#include "LensCalibrationDialog.h"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace coopdyna {

namespace {

cv::Mat toBgr(const QImage& image) {
    const QImage rgb = image.convertToFormat(QImage::Format_RGB888);
    const cv::Mat view(rgb.height(), rgb.width(), CV_8UC3, const_cast<uchar*>(rgb.constBits()),
                       static_cast<std::size_t>(rgb.bytesPerLine()));
    cv::Mat bgr;
    cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
    return bgr;
}

QImage toImage(const cv::Mat& bgr) {
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return QImage(rgb.data, rgb.cols, rgb.rows, static_cast<qsizetype>(rgb.step),
                  QImage::Format_RGB888)
        .copy();
}

} // namespace

LensCalibrationDialog::LensCalibrationDialog(std::function<QImage()> grabFrame,
                                             QString defaultSavePath, QWidget* parent)
    : QDialog(parent), grab_(std::move(grabFrame)), defaultSavePath_(std::move(defaultSavePath)) {
    setObjectName(QStringLiteral("lens-calibration"));
    setWindowTitle(tr("Calibrate lens"));
    auto* layout = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    cols_ = new QSpinBox;
    cols_->setRange(3, 100);
    cols_->setValue(9);
    rows_ = new QSpinBox;
    rows_->setRange(3, 100);
    rows_->setValue(6);
    squareMm_ = new QDoubleSpinBox;
    squareMm_->setRange(1, 1000);
    squareMm_->setValue(25);
    squareMm_->setSuffix(tr(" mm"));
    auto* size = new QHBoxLayout;
    size->addWidget(cols_);
    size->addWidget(new QLabel(QStringLiteral("x")));
    size->addWidget(rows_);
    form->addRow(tr("Inner corners (columns x rows)"), size);
    form->addRow(tr("Square side"), squareMm_);
    layout->addLayout(form);

    auto* buttons = new QHBoxLayout;
    auto* grab = new QPushButton(tr("&Grab frame"));
    grab->setObjectName(QStringLiteral("lens-grab"));
    grab->setEnabled(static_cast<bool>(grab_));
    auto* load = new QPushButton(tr("&Load images…"));
    auto* clear = new QPushButton(tr("C&lear"));
    buttons->addWidget(grab);
    buttons->addWidget(load);
    buttons->addWidget(clear);
    layout->addLayout(buttons);

    auto* body = new QHBoxLayout;
    list_ = new QListWidget;
    list_->setMinimumWidth(220);
    preview_ = new QLabel;
    preview_->setMinimumSize(480, 270);
    preview_->setAlignment(Qt::AlignCenter);
    body->addWidget(list_);
    body->addWidget(preview_, 1);
    layout->addLayout(body, 1);
    rms_ = new QLabel(tr("Hold a chessboard in front of the camera at different angles and grab "
                         "at least 3 views (10-20 covering the corners are better)."));
    rms_->setObjectName(QStringLiteral("lens-rms"));
    rms_->setWordWrap(true);
    layout->addWidget(rms_);
    undistorted_ = new QCheckBox(tr("Show the &undistorted image"));
    undistorted_->setObjectName(QStringLiteral("lens-undistorted"));
    layout->addWidget(undistorted_);
    connect(undistorted_, &QCheckBox::toggled, this, [this] { showView(list_->currentRow()); });
    auto* box = new QDialogButtonBox(QDialogButtonBox::Close);
    save_ = box->addButton(tr("&Save intrinsics…"), QDialogButtonBox::ActionRole);
    save_->setEnabled(false);
    layout->addWidget(box);

    connect(grab, &QPushButton::clicked, this, [this] { grabView(); });
    connect(load, &QPushButton::clicked, this, [this] {
        loadImages(QFileDialog::getOpenFileNames(this, tr("Chessboard photos"), QString(),
                                                 tr("Images (*.png *.jpg *.jpeg *.bmp *.tif)")));
    });
    connect(clear, &QPushButton::clicked, this, &LensCalibrationDialog::clearViews);
    connect(list_, &QListWidget::currentRowChanged, this, &LensCalibrationDialog::showView);
    connect(box, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(save_, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Save lens intrinsics"),
                                                          defaultSavePath_, tr("JSON (*.json)"));
        if (path.isEmpty()) return;
        const QString error = save(path);
        if (!error.isEmpty()) rms_->setText(error);
    });
    // A different board invalidates the views found so far.
    for (QSpinBox* s : {cols_, rows_})
        connect(s, &QSpinBox::valueChanged, this, &LensCalibrationDialog::clearViews);
    connect(squareMm_, &QDoubleSpinBox::valueChanged, this, [this] { refit(); });
}

ChessboardSpec LensCalibrationDialog::board() const {
    return {cols_->value(), rows_->value(), squareMm_->value() / 1000.0};
}

void LensCalibrationDialog::clearViews() {
    views_.clear();
    corners_.clear();
    size_ = cv::Size();
    list_->clear();
    preview_->clear();
    refit();
}

bool LensCalibrationDialog::addView(const QImage& image, const QString& name) {
    View view;
    view.name = name;
    if (image.isNull()) {
        list_->addItem(tr("%1: skipped (no image)").arg(name));
        views_.push_back(view);
        return false;
    }
    cv::Mat bgr = toBgr(image);
    view.raw = bgr.clone();
    if (size_.width > 0 && bgr.size() != size_) {
        list_->addItem(tr("%1: skipped (%2x%3, the first view is %4x%5)")
                           .arg(name)
                           .arg(bgr.cols)
                           .arg(bgr.rows)
                           .arg(size_.width)
                           .arg(size_.height));
        view.image = image;
        views_.push_back(view);
        return false;
    }
    const auto corners = findChessboard(bgr, board());
    if (corners) {
        if (size_.width == 0) size_ = bgr.size();
        cv::drawChessboardCorners(bgr, cv::Size(cols_->value(), rows_->value()), *corners, true);
        view.cornersIndex = static_cast<int>(corners_.size());
        corners_.push_back(*corners);
    }
    view.image = toImage(bgr);
    views_.push_back(view);
    list_->addItem(corners ? tr("%1: %2 corners").arg(name).arg(corners->size())
                           : tr("%1: skipped (no %2x%3 board found)")
                                 .arg(name)
                                 .arg(cols_->value())
                                 .arg(rows_->value()));
    list_->setCurrentRow(list_->count() - 1);
    if (corners) refit();
    return corners.has_value();
}

bool LensCalibrationDialog::grabView() {
    if (!grab_) return false;
    return addView(grab_(), tr("frame %1").arg(++grabbed_));
}

void LensCalibrationDialog::loadImages(const QStringList& paths) {
    for (const QString& path : paths)
        addView(QImage(path), QFileInfo(path).fileName());
}

void LensCalibrationDialog::refit() {
    fit_.reset();
    if (static_cast<int>(corners_.size()) >= kMinLensViews) {
        try {
            fit_ = calibrateLens(corners_, board(), size_);
        } catch (const LensCalibrationError& e) {
            rms_->setText(QString::fromStdString(e.what()));
        }
    }
    save_->setEnabled(fit_.has_value());
    if (fit_) {
        const CameraIntrinsics& c = fit_->intrinsics;
        rms_->setText(tr("%1 views: rms %2 px, fx %3, fy %4, k1 %5, k2 %6")
                          .arg(c.views)
                          .arg(c.rmsPx, 0, 'f', 3)
                          .arg(c.fx(), 0, 'f', 1)
                          .arg(c.fy(), 0, 'f', 1)
                          .arg(c.distCoeffs[0], 0, 'f', 4)
                          .arg(c.distCoeffs[1], 0, 'f', 4));
    } else if (corners_.size() < static_cast<std::size_t>(kMinLensViews)) {
        rms_->setText(tr("%1 of at least %2 views with the whole board")
                          .arg(corners_.size())
                          .arg(kMinLensViews));
    }
    for (int i = 0; i < list_->count() && i < static_cast<int>(views_.size()); ++i) {
        const View& v = views_[static_cast<std::size_t>(i)];
        if (!fit_ || v.cornersIndex < 0) continue;
        list_->item(i)->setText(
            tr("%1: %2 corners, rms %3 px")
                .arg(v.name)
                .arg(corners_[static_cast<std::size_t>(v.cornersIndex)].size())
                .arg(fit_->viewRmsPx[static_cast<std::size_t>(v.cornersIndex)], 0, 'f', 3));
    }
}

void LensCalibrationDialog::setShowUndistorted(bool on) {
    undistorted_->setChecked(on);
    showView(list_->currentRow());
}

QImage LensCalibrationDialog::previewImage() const {
    const int row = list_->currentRow();
    if (row < 0 || row >= static_cast<int>(views_.size())) return {};
    const View& v = views_[static_cast<std::size_t>(row)];
    if (!undistorted_->isChecked() || !fit_ || v.raw.empty() || v.raw.size() != size_)
        return v.image;
    const CameraIntrinsics& c = fit_->intrinsics;
    cv::Matx33d k;
    for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col)
            k(r, col) = c.cameraMatrix(r, col);
    const cv::Matx<double, 1, 5> d(c.distCoeffs[0], c.distCoeffs[1], c.distCoeffs[2],
                                   c.distCoeffs[3], c.distCoeffs[4]);
    cv::Mat flat;
    cv::undistort(v.raw, flat, k, d);
    return toImage(flat);
}

void LensCalibrationDialog::showView(int) {
    const QImage image = previewImage();
    if (image.isNull()) {
        preview_->clear();
        return;
    }
    preview_->setPixmap(QPixmap::fromImage(image).scaled(preview_->size(), Qt::KeepAspectRatio,
                                                         Qt::SmoothTransformation));
}

QString LensCalibrationDialog::save(const QString& path) {
    if (!fit_) return tr("No calibration yet: at least %1 views are needed").arg(kMinLensViews);
    const std::string error = saveIntrinsicsFile(fit_->intrinsics, path);
    if (!error.empty()) return QString::fromStdString(error);
    rms_->setText(tr("Saved %1 (rms %2 px). Use it with calibrate --camera.")
                      .arg(path)
                      .arg(fit_->intrinsics.rmsPx, 0, 'f', 3));
    saved_ = fit_->intrinsics;
    emit intrinsicsSaved(path, fit_->intrinsics);
    return {};
}

} // namespace coopdyna
