// libFuzzer target: robots.json feeds two readers, the tracker's markers (RobotMarkerConfig) and
// the rig's physics/controller (RigConfigFile). Each either accepts (then what it read, written
// back as JSON, reads back to the same values, and an accepted rig config is usable) or refuses
// with an error that starts with the source name (`fuzz:LINE:COL:` for a JSON syntax error).
#include "FuzzRefusal.h"
#include "rig/RigConfigFile.h"
#include "vision/RobotMarkerConfig.h"

#include <QJsonDocument>
#include <QJsonObject>
#include <cstdlib>

using namespace coopdyna;

namespace {

void checkMarkers(const QByteArray& json) {
    const RobotConfigLoad load = robotMarkerConfigFromJson(json, "fuzz");
    if (!load.config) {
        if (!fuzz::namesTheSource(load.error, "fuzz", json)) std::abort();
        return;
    }
    const RobotMarkerConfig& c = *load.config;
    const RobotConfigLoad back = robotMarkerConfigFromJson(robotMarkerConfigToJson(c), "again");
    if (!back.config) std::abort();
    const RobotMarkerConfig& b = *back.config;
    if (b.marker.bodyDiameter != c.marker.bodyDiameter ||
        b.marker.frontDiameter != c.marker.frontDiameter ||
        b.marker.frontOffset != c.marker.frontOffset || b.robots.size() != c.robots.size() ||
        b.marker.arucoDictionary != c.marker.arucoDictionary ||
        (c.usesAruco() && b.marker.arucoSide != c.marker.arucoSide))
        std::abort();
    for (std::size_t i = 0; i < b.robots.size(); ++i)
        if (b.robots[i].id != c.robots[i].id || b.robots[i].name != c.robots[i].name ||
            b.robots[i].bodyRgb != c.robots[i].bodyRgb ||
            b.robots[i].frontRgb != c.robots[i].frontRgb ||
            b.robots[i].arucoId != c.robots[i].arucoId)
            std::abort();
    // ArUco robots carry distinct IDs inside the dictionary.
    if (c.usesAruco()) {
        const auto info = arucoDictionaryByName(c.marker.arucoDictionary);
        if (!info) std::abort();
        for (const auto& r : c.robots)
            if (r.arucoId < 0 || r.arucoId >= info->markers) std::abort();
    }
}

QByteArray rigToJson(const rig::RobotsConfig& c) {
    const sim::RobotPhysics& p = c.physics;
    const ControllerParameters& k = c.controller;
    const QJsonObject physics{{"wheelBase", p.wheelBase},   {"topSpeed", p.topSpeed},
                              {"motorTau", p.motorTau},     {"cruise", p.cruise},
                              {"bodyRadius", p.bodyRadius}, {"speedNoise", p.speedNoise},
                              {"watchdog", p.watchdog}};
    const QJsonObject controller{{"arrivalRadius", k.arrivalRadius},
                                 {"kp", k.kp},
                                 {"ki", k.ki},
                                 {"kd", k.kd},
                                 {"integralLimit", k.integralLimit},
                                 {"maxDifferential", k.maxDifferential},
                                 {"turnInPlaceAngle", k.turnInPlaceAngle}};
    return QJsonDocument(QJsonObject{{"physics", physics}, {"controller", controller}}).toJson();
}

bool same(const rig::RobotsConfig& a, const rig::RobotsConfig& b) {
    const sim::RobotPhysics &p = a.physics, &q = b.physics;
    const ControllerParameters &k = a.controller, &l = b.controller;
    return p.wheelBase == q.wheelBase && p.topSpeed == q.topSpeed && p.motorTau == q.motorTau &&
           p.cruise == q.cruise && p.bodyRadius == q.bodyRadius && p.speedNoise == q.speedNoise &&
           p.watchdog == q.watchdog && k.arrivalRadius == l.arrivalRadius && k.kp == l.kp &&
           k.ki == l.ki && k.kd == l.kd && k.integralLimit == l.integralLimit &&
           k.maxDifferential == l.maxDifferential && k.turnInPlaceAngle == l.turnInPlaceAngle;
}

void checkRig(const QByteArray& json) {
    const rig::RobotsConfigLoad load = rig::parseRobotsConfig(json, QStringLiteral("fuzz"));
    if (!load.config) {
        if (!fuzz::namesTheSource(load.error.toStdString(), "fuzz", json)) std::abort();
        return;
    }
    if (sim::validate(load.config->physics) || validate(load.config->controller)) std::abort();
    const rig::RobotsConfigLoad back =
        rig::parseRobotsConfig(rigToJson(*load.config), QStringLiteral("again"));
    if (!back.config || !same(*back.config, *load.config)) std::abort();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const QByteArray json(reinterpret_cast<const char*>(data), static_cast<qsizetype>(size));
    checkMarkers(json);
    checkRig(json);
    return 0;
}
