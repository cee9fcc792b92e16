#include "RunBackend.h"

namespace coopdyna {

void RunBackend::acceptTrackedCells() {
    emit errorOccurred(RunCause::Placement,
                       tr("The %1 places its robots itself: there are no tracked cells to accept")
                           .arg(traits().title));
}

} // namespace coopdyna
