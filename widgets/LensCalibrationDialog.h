// Camera > Calibrate lens: collects chessboard views (grabbed from the live camera or loaded from
// files), shows each view's corners and the running RMS, and saves the lens intrinsics.
#pragma once

#include "vision/CameraIntrinsics.h"
#include "vision/LensCalibration.h"

#include <QDialog>
#include <QImage>
#include <QString>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;
class QSpinBox;

namespace coopdyna {

class LensCalibrationDialog : public QDialog {
    Q_OBJECT
public:
    // `grabFrame` returns the newest camera frame (a null image when there is none; no grab button
    // without it). `defaultSavePath` is offered by Save (e.g. the session folder's camera.json).
    LensCalibrationDialog(std::function<QImage()> grabFrame, QString defaultSavePath,
                          QWidget* parent = nullptr);

    // Adds one view: looks for the board, lists the view as found or skipped, refits when at least
    // three views were found. Returns whether the board was found. Views of another size than the
    // first are refused (listed as skipped with the reason).
    bool addView(const QImage& image, const QString& name);
    bool grabView(); // addView(grabFrame(), "frame N")
    // Preview the selected view through the current fit's undistortion (cv::undistort): straight
    // edges of the board and the arena must come out straight.
    void setShowUndistorted(bool on);
    QImage previewImage() const;               // what the preview shows for the selected view
    void loadImages(const QStringList& paths); // addView for each readable image

    int foundViews() const { return static_cast<int>(corners_.size()); }
    const std::optional<LensCalibration>& calibration() const { return fit_; }
    // The intrinsics last saved from this dialog (the lens the station should use).
    const std::optional<CameraIntrinsics>& savedIntrinsics() const { return saved_; }
    // Writes the intrinsics to `path`; returns an empty string or the error naming the file.
    QString save(const QString& path);
    ChessboardSpec board() const;

signals:
    void intrinsicsSaved(const QString& path, const coopdyna::CameraIntrinsics& intrinsics);

private:
    void refit();
    void showView(int row);
    void clearViews();

    std::function<QImage()> grab_;
    QString defaultSavePath_;
    QSpinBox* cols_ = nullptr;
    QSpinBox* rows_ = nullptr;
    QDoubleSpinBox* squareMm_ = nullptr;
    QListWidget* list_ = nullptr;
    QLabel* preview_ = nullptr;
    QLabel* rms_ = nullptr;
    QCheckBox* undistorted_ = nullptr;
    QPushButton* save_ = nullptr;
    struct View {
        QString name;
        QImage image; // with the corners drawn when found
        cv::Mat raw;  // BGR as grabbed, for the undistorted preview
        int cornersIndex = -1;
    };
    std::vector<View> views_;
    std::vector<std::vector<cv::Point2f>> corners_;
    cv::Size size_;
    std::optional<LensCalibration> fit_;
    int grabbed_ = 0;
    std::optional<CameraIntrinsics> saved_;
};

} // namespace coopdyna
