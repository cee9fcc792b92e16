// Serves camera frames as an MJPEG stream over HTTP on 127.0.0.1, for
// cv::VideoCapture("http://...").
#pragma once

#include <QByteArray>
#include <QObject>
#include <QTcpServer>
#include <opencv2/core.hpp>
#include <vector>

class QTcpSocket;

namespace coopdyna::rig {

class MjpegServer : public QObject {
    Q_OBJECT
public:
    explicit MjpegServer(QObject* parent = nullptr);
    ~MjpegServer() override;

    // Listens on 127.0.0.1:`port` (0 picks a free port); false with errorString() on failure.
    bool listen(quint16 port);
    quint16 port() const;
    QString errorString() const { return server_.errorString(); }
    int clients() const { return static_cast<int>(streaming_.size()); }

    // Encodes `bgr` (CV_8UC3) once and sends it to every streaming client. A client that has not
    // taken the previous frames yet skips this one: it always gets the newest, never a backlog.
    void publish(const cv::Mat& bgr, int jpegQuality = 80);

private:
    void onNewConnection();
    void onReadyRead(QTcpSocket* socket);
    void drop(QTcpSocket* socket);

    QTcpServer server_;
    std::vector<QTcpSocket*> waiting_;   // request not complete yet (owned by server_ via parent)
    std::vector<QTcpSocket*> streaming_; // headers sent, frames follow
    qint64 lastFrameBytes_ = 0;
};

} // namespace coopdyna::rig
