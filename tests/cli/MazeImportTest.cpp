// `coopdyna-cli maze import` and `--maze FILE.map` as a user runs them: a real process, real files.
#include "support/CliProcess.h"

#include <QFile>
#include <QTemporaryDir>
#include <gtest/gtest.h>

namespace {

using coopdyna::testing::fileLines;
using coopdyna::testing::mazePath;
using coopdyna::testing::runCli;

void write(const QString& path, const char* text) {
    QFile f(path);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(text);
}

} // namespace

TEST(MazeImportCli, WritesAMazeWithTheDefaultHomeAndGoal) {
    QTemporaryDir dir;
    const QString out = dir.filePath("r.maze");
    const auto r =
        runCli({"maze", "import", mazePath("movingai/random-32-32-10.map"), "--out", out});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_TRUE(r.out.contains("home 0,0")) << r.out.toStdString();
    EXPECT_TRUE(r.out.contains("shortest path 62")) << r.out.toStdString();
    const QStringList rows = fileLines(out);
    ASSERT_EQ(rows.size(), 34); // the name and cell lines and 32 rows
    EXPECT_EQ(rows[0], "; name: random-32-32-10");
    EXPECT_TRUE(rows[2].startsWith("S......#")) << rows[2].toStdString();
    int goals = 0;
    for (const QString& row : rows)
        goals += static_cast<int>(row.count('G'));
    EXPECT_EQ(goals, 1);
    // The written maze runs like any other, and so does the .map itself, with the same result.
    const auto viaMaze = runCli({"experiment", "--maze", out, "--trials", "2", "--runs", "1"});
    const auto viaMap = runCli({"experiment", "--maze", mazePath("movingai/random-32-32-10.map"),
                                "--trials", "2", "--runs", "1"});
    ASSERT_EQ(viaMaze.exitCode, 0) << viaMaze.err.toStdString();
    ASSERT_EQ(viaMap.exitCode, 0) << viaMap.err.toStdString();
    EXPECT_TRUE(viaMap.out.contains("shortest path: robot 1 62")) << viaMap.out.toStdString();
    // Everything after the first line (which names the file) is the same.
    EXPECT_EQ(viaMaze.out.section('\n', 1), viaMap.out.section('\n', 1));
}

TEST(MazeImportCli, HomeAndGoalCanBeGiven) {
    QTemporaryDir dir;
    const QString out = dir.filePath("loop.maze");
    const auto r = runCli({"maze", "import", mazePath("movingai/loop.map"), "--out", out, "--home",
                           "0,3", "--goal", "3,0"});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QStringList rows = fileLines(out);
    ASSERT_EQ(rows.size(), 6);
    EXPECT_EQ(rows[2], "...S");
    EXPECT_EQ(rows[5], "G...");
}

TEST(MazeImportCli, BadInputExitsTwoNamesTheLineAndWritesNothing) {
    QTemporaryDir dir;
    const QString bad = dir.filePath("bad.map");
    write(bad, "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n");
    const QString out = dir.filePath("never.maze");
    auto r = runCli({"maze", "import", bad, "--out", out});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains(bad + ":6: unexpected character 'x' in column 2"))
        << r.err.toStdString();
    EXPECT_FALSE(QFile::exists(out));
    r = runCli({"experiment", "--maze", bad});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains(bad + ":6:")) << r.err.toStdString();
    r = runCli({"maze", "import", mazePath("movingai/loop.map"), "--out", out, "--home", "1,1"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("home 1,1 is not a cell")) << r.err.toStdString();
    r = runCli({"maze", "import", mazePath("movingai/loop.map"), "--out", out, "--goal", "a"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("--goal: 'a' is not ROW,COLUMN")) << r.err.toStdString();
    r = runCli({"maze", "import", "--out", out});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_FALSE(QFile::exists(out));
}
