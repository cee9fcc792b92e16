#include "GroundToDevice.h"

#include <algorithm>
#include <cmath>

namespace coopdyna {

namespace {

// QTransform uses row vectors (p' = p * M); Eigen's homography column vectors (p' = H * p).
QTransform toQTransform(const Eigen::Matrix3d& h) {
    return QTransform(h(0, 0), h(1, 0), h(2, 0), h(0, 1), h(1, 1), h(2, 1), h(0, 2), h(1, 2),
                      h(2, 2));
}

} // namespace

GroundToDevice::GroundToDevice(CameraGroundMap camera, const QTransform& imageToDevice)
    : projective_(toQTransform(camera.homography().groundToImage()) * imageToDevice),
      camera_(std::move(camera)), imageToDevice_(imageToDevice) {}

QPointF GroundToDevice::map(QPointF ground) const {
    return map(QVector<QPointF>{ground}).front();
}

QVector<QPointF> GroundToDevice::map(const QVector<QPointF>& ground) const {
    QVector<QPointF> out;
    out.reserve(ground.size());
    if (!curved()) {
        for (const QPointF& g : ground)
            out.append(projective_.map(g));
        return out;
    }
    std::vector<Eigen::Vector2d> in;
    in.reserve(static_cast<std::size_t>(ground.size()));
    for (const QPointF& g : ground)
        in.emplace_back(g.x(), g.y());
    const auto image = camera_->toImage(in);
    for (qsizetype i = 0; i < ground.size(); ++i) {
        const auto& px = image[static_cast<std::size_t>(i)];
        // On the horizon there is no image point; the homography's own answer stands in.
        out.append(px ? imageToDevice_.map(QPointF(px->x(), px->y())) : projective_.map(ground[i]));
    }
    return out;
}

GroundToDevice GroundToDevice::then(const QTransform& after) const {
    GroundToDevice out = *this;
    out.projective_ = projective_ * after;
    out.imageToDevice_ = imageToDevice_ * after;
    return out;
}

QPolygonF GroundToDevice::polyline(const QLineF& ground, double maxStepPx) const {
    if (!curved()) return QPolygonF{projective_.map(ground.p1()), projective_.map(ground.p2())};
    const double lengthPx =
        QLineF(projective_.map(ground.p1()), projective_.map(ground.p2())).length();
    const int pieces =
        std::clamp(static_cast<int>(std::ceil(lengthPx / std::max(0.5, maxStepPx))), 1, 512);
    QVector<QPointF> samples;
    samples.reserve(pieces + 1);
    for (int i = 0; i <= pieces; ++i)
        samples.append(ground.pointAt(static_cast<double>(i) / pieces));
    return QPolygonF(map(samples));
}

QTransform GroundToDevice::localTransform(const QRectF& groundRect) const {
    if (!curved()) return projective_;
    const QPolygonF from{groundRect.topLeft(), groundRect.topRight(), groundRect.bottomRight(),
                         groundRect.bottomLeft()};
    const QPolygonF to(map(QVector<QPointF>(from.begin(), from.end())));
    QTransform t;
    if (!QTransform::quadToQuad(from, to, t)) return projective_;
    return t;
}

} // namespace coopdyna
