// `coopdyna-cli calibrate`: fits the image -> ground homography from a `u v x y` points file.
#pragma once

#include <QStringList>

namespace coopdyna::cli {

int runCalibrateCommand(const QStringList& args);

} // namespace coopdyna::cli
