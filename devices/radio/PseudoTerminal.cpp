#include "radio/PseudoTerminal.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

namespace coopdyna::radio {

PseudoTerminal::PseudoTerminal() {
    master_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (master_ < 0) throw std::runtime_error(std::string("posix_openpt: ") + std::strerror(errno));
    if (grantpt(master_) != 0 || unlockpt(master_) != 0) {
        ::close(master_);
        throw std::runtime_error("grantpt/unlockpt failed");
    }
    const char* name = ptsname(master_);
    if (!name) {
        ::close(master_);
        throw std::runtime_error("ptsname failed");
    }
    slave_ = name;
    // Raw mode on the master side too, so the bytes pass untouched.
    termios t{};
    if (tcgetattr(master_, &t) == 0) {
        cfmakeraw(&t);
        tcsetattr(master_, TCSANOW, &t);
    }
}

PseudoTerminal::~PseudoTerminal() {
    close();
}

std::vector<std::uint8_t> PseudoTerminal::readAvailable() {
    std::vector<std::uint8_t> out;
    if (master_ < 0) return out;
    std::uint8_t buf[4096];
    for (;;) {
        const ssize_t n = ::read(master_, buf, sizeof buf);
        if (n <= 0) break;
        out.insert(out.end(), buf, buf + n);
    }
    return out;
}

void PseudoTerminal::close() {
    if (master_ >= 0) ::close(master_);
    master_ = -1;
}

} // namespace coopdyna::radio
