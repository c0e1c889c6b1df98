// io::OutputFiles: a command's outputs all or nothing, no temporary left either way.
#include "rmpc/io/output_files.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <iterator>
#include <stdexcept>
#include <string>
#include "file_text.h"
#include "scratch_dir.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using rmpc::io::OutputFiles;

namespace {

fs::path work_dir(const std::string& name) {
  return rmpc_test::scratch_dir("output_files_test", name);
}

long entries(const fs::path& dir) {
  return static_cast<long>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

}  // namespace

TEST_CASE("committed files replace the old ones; nothing else is left") {
  const fs::path dir = work_dir("commit");
  rmpc_test::write_file_text(dir / "a.txt", "old a");
  OutputFiles out;
  out.write(dir / "a.txt", "new a");
  out.write_with(dir / "b.txt",
                 [](const fs::path& tmp) { rmpc_test::write_file_text(tmp, "new b"); });
  CHECK(rmpc_test::file_text(dir / "a.txt") == "old a");  // nothing in place before commit()
  CHECK_FALSE(fs::exists(dir / "b.txt"));
  out.commit();
  CHECK(rmpc_test::file_text(dir / "a.txt") == "new a");
  CHECK(rmpc_test::file_text(dir / "b.txt") == "new b");
  CHECK(entries(dir) == 2);
  CHECK_THROWS_AS(out.write(dir / "c.txt", "late"), std::logic_error);
}

TEST_CASE("outputs not committed leave nothing new or changed") {
  const fs::path dir = work_dir("abandon");
  rmpc_test::write_file_text(dir / "a.txt", "old a");
  {
    OutputFiles out;
    out.create_directories(dir / "new" / "deeper");
    out.write(dir / "new" / "deeper" / "x.txt", "x");
    out.write(dir / "a.txt", "new a");
  }
  CHECK(rmpc_test::file_text(dir / "a.txt") == "old a");
  CHECK(entries(dir) == 1);  // the directories it made are gone too
}

TEST_CASE("a writer's failure names the file, not the temporary, and leaves nothing") {
  const fs::path dir = work_dir("writer");
  OutputFiles out;
  out.write(dir / "first.txt", "1");
  CHECK_THROWS_WITH(out.write_with(dir / "second.txt",
                                   [](const fs::path& tmp) {
                                     rmpc_test::write_file_text(tmp, "half");
                                     throw std::runtime_error(tmp.string() + ": disk full");
                                   }),
                    (dir / "second.txt").string() + ": disk full");
  CHECK_THROWS_WITH(out.write_with(dir / "third.txt", [](const fs::path&) {}),
                    Contains("third.txt: was not written"));
  CHECK_THROWS_WITH(out.write(dir / "missing" / "r.html", "x"),
                    Contains((dir / "missing" / "r.html").string() + ": cannot open"));
  CHECK_THROWS_AS(out.write(dir / "first.txt", "again"), std::invalid_argument);
  out.write(dir / "fourth.txt", "4");
  CHECK_THROWS_AS(out.commit(), std::logic_error);  // an incomplete set is not put in place
  CHECK_FALSE(fs::exists(dir / "first.txt"));
  CHECK_FALSE(fs::exists(dir / "fourth.txt"));
}

TEST_CASE("a directory in the way of the last file: the earlier files stay as they were") {
  const fs::path dir = work_dir("in_the_way");
  rmpc_test::write_file_text(dir / "run.csv", "old run");
  fs::create_directories(dir / "run.plan.csv" / "inside");
  {
    OutputFiles out;
    out.write(dir / "run.csv", "new run");
    out.write(dir / "fresh.csv", "new file");
    out.write(dir / "run.plan.csv", "new plans");
    CHECK_THROWS_WITH(out.commit(), (dir / "run.plan.csv").string() +
                                        ": cannot write the file: a directory is in the way");
  }
  CHECK(rmpc_test::file_text(dir / "run.csv") == "old run");
  CHECK_FALSE(fs::exists(dir / "fresh.csv"));
  CHECK(fs::is_directory(dir / "run.plan.csv" / "inside"));
  CHECK(entries(dir) == 2);  // run.csv and the directory: no temporary, no backup
}

TEST_CASE("a single report replaces the old one whole") {
  const fs::path dir = work_dir("single");
  for (const char* text : {"first", "second"}) {
    OutputFiles out;
    out.write(dir / "r.html", text);
    out.commit();
  }
  CHECK(rmpc_test::file_text(dir / "r.html") == "second");
  CHECK(entries(dir) == 1);
}
