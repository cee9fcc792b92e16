#include "rig/RigConfigFile.h"

#include "files/JsonObjectText.h"
#include "files/TextFileReader.h"

#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>
#include <map>

namespace coopdyna::rig {

namespace {

struct Bad {
    QString message;
};

void readSection(const QJsonObject& root, const QString& section,
                 const std::map<QString, double*>& fields) {
    if (!root.contains(section)) return;
    if (!root.value(section).isObject())
        throw Bad{QStringLiteral("\"%1\" must be an object").arg(section)};
    const QJsonObject o = root.value(section).toObject();
    for (auto it = o.begin(); it != o.end(); ++it) {
        const auto f = fields.find(it.key());
        if (f == fields.end())
            throw Bad{QStringLiteral("unknown key \"%1.%2\"").arg(section, it.key())};
        if (!it.value().isDouble())
            throw Bad{QStringLiteral("\"%1.%2\" must be a number").arg(section, it.key())};
        *f->second = it.value().toDouble();
    }
}

} // namespace

RobotsConfigLoad parseRobotsConfig(const QByteArray& json, const QString& name) {
    const JsonObjectParse parse = parseJsonObject(json, name.toStdString());
    if (!parse.object) return {std::nullopt, QString::fromStdString(parse.error)};
    const QJsonObject& root = *parse.object;
    RobotsConfig c;
    try {
        for (auto it = root.begin(); it != root.end(); ++it)
            // "marker" and "robots" are the tracker's part of the same robots.json (vision).
            if (it.key() != "physics" && it.key() != "controller" && it.key() != "marker" &&
                it.key() != "robots")
                throw Bad{
                    QStringLiteral("unknown key \"%1\" (physics, controller, marker or robots)")
                        .arg(it.key())};
        sim::RobotPhysics& p = c.physics;
        readSection(root, "physics",
                    {{"wheelBase", &p.wheelBase},
                     {"topSpeed", &p.topSpeed},
                     {"motorTau", &p.motorTau},
                     {"cruise", &p.cruise},
                     {"bodyRadius", &p.bodyRadius},
                     {"speedNoise", &p.speedNoise},
                     {"watchdog", &p.watchdog}});
        ControllerParameters& k = c.controller;
        readSection(root, "controller",
                    {{"arrivalRadius", &k.arrivalRadius},
                     {"kp", &k.kp},
                     {"ki", &k.ki},
                     {"kd", &k.kd},
                     {"integralLimit", &k.integralLimit},
                     {"maxDifferential", &k.maxDifferential},
                     {"turnInPlaceAngle", &k.turnInPlaceAngle}});
        if (auto problem = sim::validate(p))
            throw Bad{QString::fromStdString("physics: " + *problem)};
        if (auto problem = validate(k))
            throw Bad{QString::fromStdString("controller: " + *problem)};
    } catch (const Bad& bad) {
        return {std::nullopt, name + ": " + bad.message};
    }
    return {c, {}};
}

RobotsFileLoad loadRobotsFile(const QString& path) {
    const TextFile file = readTextFile(path);
    if (!file.error.empty())
        return {std::nullopt, std::nullopt, QString::fromStdString(file.error)};
    const QByteArray json = QByteArray::fromStdString(file.text);
    RobotsConfigLoad physics = parseRobotsConfig(json, path);
    if (!physics.config) return {std::nullopt, std::nullopt, physics.error};
    RobotsFileLoad out{physics.config, std::nullopt, {}};
    // Well-formed JSON by now (parseRobotsConfig checked it): the markers only if it has them.
    if (QJsonDocument::fromJson(json).object().contains(QStringLiteral("robots"))) {
        RobotConfigLoad m = robotMarkerConfigFromJson(json, path.toStdString());
        if (!m.config) return {std::nullopt, std::nullopt, QString::fromStdString(m.error)};
        out.markers = std::move(m.config);
    }
    return out;
}

RobotsConfigLoad loadRobotsConfig(const QString& path) {
    const TextFile file = readTextFile(path);
    if (!file.error.empty()) return {std::nullopt, QString::fromStdString(file.error)};
    return parseRobotsConfig(QByteArray::fromStdString(file.text), path);
}

} // namespace coopdyna::rig
