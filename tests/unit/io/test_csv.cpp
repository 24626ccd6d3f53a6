// CSV: shortest round-trip formatting, reading back, golden comparison.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/csv.hpp"

using namespace uavmpc;

TEST_CASE("Trace CSV values read back bit for bit", "[io]") {
  sim::Trace t({"t", "y_p"}, 4);
  const double values[] = {0.1, 1.0 / 3.0, -2.5e-300, 123456789.123456789};
  for (int r = 0; r < 4; ++r) {
    t.at(r, 0) = r * 0.1;
    t.at(r, 1) = values[r];
  }
  const std::string path = "test_csv_roundtrip.csv";
  io::WriteTraceCsv(t, path);
  const auto back = io::ReadTraceCsv(path);
  std::remove(path.c_str());
  REQUIRE(back.columns() == t.columns());
  for (int r = 0; r < 4; ++r) CHECK(back.at(r, 1) == values[r]);
  CHECK(io::FormatTraceCsv(t).substr(0, 14) == "t,y_p\n0,0.1\n0.");
}

TEST_CASE("Golden comparison reports the first difference beyond tolerance", "[io]") {
  sim::Trace a({"t", "y_p", "qp_status"}, 2), g({"t", "y_p", "qp_status"}, 2);
  a.at(1, 0) = g.at(1, 0) = 0.1;
  g.at(1, 1) = 1.0;
  a.at(1, 1) = 1.0 + 5e-7;
  const std::vector<io::ColumnTolerance> tol{{"qp_", 0, 0}, {"", 1e-7, 1e-6}};
  CHECK(io::CompareTraces(a, g, tol).equal);
  a.at(1, 1) = 1.0 + 2e-6;
  const auto res = io::CompareTraces(a, g, tol);
  CHECK_FALSE(res.equal);
  CHECK(res.message.find("row 2 (t = 0.1), column y_p") == 0);
  a.at(1, 1) = 1.0;
  a.at(0, 2) = 1;
  CHECK_FALSE(io::CompareTraces(a, g, tol).equal);
  sim::Trace other({"t", "y_q", "qp_status"}, 2);
  CHECK(io::CompareTraces(other, g, tol).message.find("headers differ") == 0);
}

TEST_CASE("Writing to an impossible path throws IoError and leaves nothing", "[io]") {
  CHECK_THROWS_AS(io::WriteFileAtomic("/nonexistent-dir/x.csv", "x"), IoError);
}

TEST_CASE("Reading a malformed CSV names the line", "[io]") {
  const std::string path = "test_csv_bad.csv";
  std::ofstream(path) << "t,y\n0,1\n0.1,abc\n";
  try {
    io::ReadTraceCsv(path);
    FAIL("no exception");
  } catch (const IoError& e) {
    CHECK(std::string(e.what()) == path + ":3: not a number: 'abc'");
  }
  std::remove(path.c_str());
}

TEST_CASE("A streamed trace CSV is the formatted text, and a staged file appears only on commit", "[io]") {
  sim::Trace t({"t", "y_p", "u_delta_a"}, 5000);  // ~150 kB: several 64 kB pieces
  for (int r = 0; r < 5000; ++r) {
    t.at(r, 0) = r * 0.02;
    t.at(r, 1) = std::sin(0.01 * r) / 3.0;
    t.at(r, 2) = r % 7 == 0 ? 0.0 : -1.0 / (r + 1);
  }
  const std::string path = "test_csv_streamed.csv";
  {
    io::StagedFile file(path);
    io::WriteTraceCsv(t, file);
    CHECK_FALSE(std::ifstream(path).good());  // not there before the commit
  }
  CHECK_FALSE(std::ifstream(path).good());  // destroyed uncommitted: nothing left
  io::WriteTraceCsv(t, path);
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(path.c_str());
  CHECK(text.size() > 2 * 64 * 1024);
  CHECK(text == io::FormatTraceCsv(t));
  io::StagedFile twice(path);
  twice.Commit();
  CHECK_THROWS_AS(twice.Commit(), IoError);
  std::remove(path.c_str());
  CHECK_THROWS_AS(io::StagedFile("no_such_directory/x.csv"), IoError);
}

TEST_CASE("A staged file has no name in its directory until it is committed", "[io]") {
  // O_TMPFILE staging: a process killed while it writes (kill -9) leaves nothing behind, not even
  // a <target>.tmp-<pid>; the committed file has the mode a new file gets under the process's
  // umask (which StagedFile reads once: this test reads it the same way, single-threaded).
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("uavmpc_staged_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directory(dir);
  const std::string path = (dir / "out.csv").string();
  auto names = [&dir] {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
    return v;
  };
  {
    io::StagedFile file(path);
    file.Write(std::string(100000, 'x'));
    CHECK(names().empty());
  }
  CHECK(names().empty());
  const mode_t mask = ::umask(0);
  ::umask(mask);
  {
    io::StagedFile file(path);
    file.Write("a,b\n");
    CHECK(names().empty());
    file.Commit();
  }
  CHECK(names() == std::vector<std::string>{"out.csv"});
  CHECK(static_cast<mode_t>(fs::status(path).permissions() & fs::perms::all) == (0666 & ~mask));
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text == "a,b\n");
  // A stale temporary of our pid (a killed process that had it) is replaced, not an error.
  std::ofstream(path + ".tmp-" + std::to_string(::getpid())) << "stale";
  io::WriteFileAtomic(path, "new");
  CHECK(names() == std::vector<std::string>{"out.csv"});
  fs::remove_all(dir);
}
