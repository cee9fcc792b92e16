// Security (issue 7): coopdyna-robotsim's MJPEG server, the only listener in the programs, is
// reachable on 127.0.0.1 and not on the machine's other addresses.
#include "rig/MjpegServer.h"

#include <QNetworkInterface>
#include <QTcpSocket>
#include <QTest>
#include <gtest/gtest.h>

using namespace coopdyna::rig;

namespace {

bool connects(const QHostAddress& address, quint16 port) {
    QTcpSocket socket;
    socket.connectToHost(address, port);
    return socket.waitForConnected(1000);
}

} // namespace

TEST(Security, TheMjpegServerListensOnLoopbackOnly) {
    MjpegServer server;
    ASSERT_TRUE(server.listen(0)) << server.errorString().toStdString();
    ASSERT_NE(server.port(), 0);
    EXPECT_TRUE(connects(QHostAddress::LocalHost, server.port()));
    int others = 0;
    for (const QHostAddress& a : QNetworkInterface::allAddresses()) {
        if (a.isLoopback() || a.protocol() != QAbstractSocket::IPv4Protocol) continue;
        ++others;
        EXPECT_FALSE(connects(a, server.port())) << a.toString().toStdString();
    }
    if (others == 0) GTEST_SKIP() << "no non-loopback IPv4 address to try";
}
