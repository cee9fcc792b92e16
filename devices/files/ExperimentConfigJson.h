// The one JSON schema of a run's settings (ExperimentConfig): the session's run-N-parameters.json,
// the checkpoint's options line (docs/gui.md, "Resuming a session") and the GUI's saved settings
// all read and write it here, from one table of keys.
#pragma once

#include "experiment/ExperimentConfig.h"

#include <QJsonObject>
#include <QString>
#include <optional>

namespace coopdyna {

enum class ConfigJsonKeys {
    Parameters, // run-N-parameters.json and the saved settings: mode ... max_steps
    Session,    // the checkpoint's options line: those + runs, epsilon, priority_threshold,
                // keep_dead_ends (everything a resumed run needs)
};

QJsonObject experimentConfigToJson(const ExperimentConfig& config, ConfigJsonKeys keys);

// Every key of `keys` present and valid, and the whole accepted by validate(); else nullopt and
// `error` names the first bad key ("'trials' is missing or invalid") or validate()'s problem.
std::optional<ExperimentConfig> experimentConfigFromJson(const QJsonObject& json,
                                                         ConfigJsonKeys keys, QString& error);

// The saved settings: a key missing or invalid keeps its default (the project preset's, as every
// front end starts from); settings that validate() refuses as a whole give the defaults.
ExperimentConfig experimentConfigFromJsonOrDefaults(const QJsonObject& json);

} // namespace coopdyna
