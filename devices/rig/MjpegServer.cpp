#include "rig/MjpegServer.h"

#include <QLoggingCategory>
#include <QTcpSocket>
#include <algorithm>
#include <opencv2/imgcodecs.hpp>

Q_LOGGING_CATEGORY(lcMjpeg, "coopdyna.mjpeg")

namespace coopdyna::rig {

namespace {
constexpr const char* kBoundary = "coopdynaframe";
}

MjpegServer::MjpegServer(QObject* parent) : QObject(parent) {
    connect(&server_, &QTcpServer::newConnection, this, &MjpegServer::onNewConnection);
}

MjpegServer::~MjpegServer() {
    // The sockets are children of server_, which is destroyed after the client lists: closed then,
    // they would call drop() on lists that are gone (ASan: heap-use-after-free). Close them now.
    server_.close();
    for (QTcpSocket* socket : server_.findChildren<QTcpSocket*>()) {
        socket->disconnect(this);
        delete socket;
    }
}

bool MjpegServer::listen(quint16 port) {
    return server_.listen(QHostAddress::LocalHost, port);
}

quint16 MjpegServer::port() const {
    return server_.serverPort();
}

void MjpegServer::onNewConnection() {
    while (QTcpSocket* socket = server_.nextPendingConnection()) {
        waiting_.push_back(socket);
        connect(socket, &QTcpSocket::readyRead, this, [this, socket] { onReadyRead(socket); });
        connect(socket, &QTcpSocket::disconnected, this, [this, socket] { drop(socket); });
    }
}

// Any GET is answered with the stream; the request's path is not looked at.
void MjpegServer::onReadyRead(QTcpSocket* socket) {
    const auto it = std::find(waiting_.begin(), waiting_.end(), socket);
    if (it == waiting_.end()) {
        socket->readAll(); // a streaming client has nothing more to say
        return;
    }
    if (!socket->canReadLine()) return;
    QByteArray request = socket->peek(8192);
    if (!request.contains("\r\n\r\n") && !request.contains("\n\n")) {
        if (request.size() >= 8192) drop(socket);
        return;
    }
    socket->readAll();
    if (!request.startsWith("GET ")) {
        socket->write("HTTP/1.0 405 Method Not Allowed\r\nConnection: close\r\n\r\n");
        socket->disconnectFromHost();
        return;
    }
    waiting_.erase(it);
    socket->write(
        QByteArray("HTTP/1.0 200 OK\r\nContent-Type: multipart/x-mixed-replace; boundary=") +
        kBoundary + "\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n");
    streaming_.push_back(socket);
    qCInfo(lcMjpeg) << "client connected," << streaming_.size() << "streaming";
}

void MjpegServer::drop(QTcpSocket* socket) {
    const auto w = std::find(waiting_.begin(), waiting_.end(), socket);
    if (w != waiting_.end()) waiting_.erase(w);
    const auto s = std::find(streaming_.begin(), streaming_.end(), socket);
    if (s != streaming_.end()) {
        streaming_.erase(s);
        qCInfo(lcMjpeg) << "client left," << streaming_.size() << "streaming";
    }
    socket->deleteLater();
}

void MjpegServer::publish(const cv::Mat& bgr, int jpegQuality) {
    if (streaming_.empty() || bgr.empty()) return;
    std::vector<uchar> jpeg;
    if (!cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, jpegQuality})) return;
    QByteArray part = QByteArray("--") + kBoundary +
                      "\r\nContent-Type: image/jpeg\r\nContent-Length: " +
                      QByteArray::number(static_cast<qint64>(jpeg.size())) + "\r\n\r\n";
    part.append(reinterpret_cast<const char*>(jpeg.data()), static_cast<qsizetype>(jpeg.size()));
    part.append("\r\n");
    lastFrameBytes_ = part.size();
    for (QTcpSocket* socket : streaming_)
        if (socket->bytesToWrite() < 2 * lastFrameBytes_) socket->write(part);
}

} // namespace coopdyna::rig
