// Ground metres -> device pixels for the arena painter: a plain transform (top-down, or a camera
// homography), or a camera's whole ground map (homography, then its lens) followed by the camera
// image -> device transform, under which straight floor lines come out curved.
#pragma once

#include "vision/CameraGroundMap.h"

#include <QLineF>
#include <QPolygonF>
#include <QRectF>
#include <QTransform>
#include <QVector>
#include <optional>

namespace coopdyna {

class GroundToDevice {
public:
    GroundToDevice(const QTransform& groundToDevice) // NOLINT: implicit on purpose
        : projective_(groundToDevice) {}
    // Floor -> raw camera pixel through `camera` (CameraGroundMap::toImage), then `imageToDevice`.
    GroundToDevice(CameraGroundMap camera, const QTransform& imageToDevice);

    QPointF map(QPointF ground) const;
    QVector<QPointF> map(const QVector<QPointF>& ground) const;
    // A lens bends the map: straight floor lines are not straight on the device.
    bool curved() const { return camera_ && camera_->lens(); }
    // The homography part alone (the whole map when not curved()).
    const QTransform& projective() const { return projective_; }
    // This map followed by `after` (device -> another device, e.g. a painter's own transform).
    GroundToDevice then(const QTransform& after) const;
    // A floor segment on the device: its two end points when not curved(), else sampled so that
    // no piece is longer than about `maxStepPx`.
    QPolygonF polyline(const QLineF& ground, double maxStepPx = 6) const;
    // The projective transform that puts the four corners of `groundRect` exactly where this map
    // does (for fills and ellipses inside one cell).
    QTransform localTransform(const QRectF& groundRect) const;

private:
    QTransform projective_; // ground -> device through the homography only
    std::optional<CameraGroundMap> camera_;
    QTransform imageToDevice_;
};

} // namespace coopdyna
