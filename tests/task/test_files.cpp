// segue::files through its API (the CLI's use is tested in tests/files): an output folder that is
// not committed leaves nothing, the signal-time cleanup removes the live temporaries, a commit
// replaces a previous output as a whole, stale temporaries are swept (live ones kept), and the
// input opener's limits.
#include "temp_dir.hpp"

#include <segue/files/files.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using segue::task::test::TempDir;

std::vector<std::string> names_in(const fs::path &dir) {
   std::vector<std::string> names;
   for (const auto &entry : fs::directory_iterator(dir))
      names.push_back(entry.path().filename().string());
   std::sort(names.begin(), names.end());
   return names;
}

std::string message_of(const std::function<void()> &f) {
   try {
      f();
   } catch (const segue::files::FileError &e) {
      return e.what();
   }
   return "(no error)";
}

} // namespace

TEST_CASE("files: an output folder that is not committed leaves nothing") {
   TempDir dir;
   {
      segue::files::OutputFolder folder((dir.path() / "run").string(), {"a.txt"});
      folder.write("a.txt", "half");
   }
   CHECK(fs::is_empty(dir.path()));
}

TEST_CASE("files: remove_live_temporaries removes a folder being written, then nothing else") {
   TempDir                    dir;
   const auto                 kept = dir.write("kept.txt", "mine");
   segue::files::OutputFolder folder((dir.path() / "run").string(), {"a.txt", "b.txt"});
   folder.write("a.txt", "1");
   folder.write("b.txt", "2");
   REQUIRE(names_in(dir.path()).size() == 2); // kept.txt and run.tmp-XXXXXX
   segue::files::remove_live_temporaries();   // what a SIGINT handler calls
   CHECK(names_in(dir.path()) == std::vector<std::string>{"kept.txt"});
}

TEST_CASE("files: a commit replaces a previous output as a whole, and refuses a foreign folder") {
   TempDir    dir;
   const auto run = (dir.path() / "run").string();
   for (const char *text : {"first", "second"}) {
      segue::files::OutputFolder folder(run, {"a.txt", "b.txt"});
      folder.write("a.txt", text);
      folder.write("b.txt", text);
      folder.commit();
   }
   CHECK(names_in(dir.path()) == std::vector<std::string>{"run", "run.lock"});
   CHECK(names_in(run) == std::vector<std::string>{"a.txt", "b.txt"});
   const auto foreign = dir.write("notes.txt", "x");
   fs::create_directory(dir.path() / "mine");
   fs::rename(foreign, dir.path() / "mine" / "notes.txt");
   CHECK_THAT(
       message_of([&] { segue::files::OutputFolder((dir.path() / "mine").string(), {"a.txt"}); }),
       Catch::Contains("holds 'notes.txt'"));
}

TEST_CASE("files: a replaceable name with '*' matches its prefix and suffix only") {
   TempDir    dir;
   const auto run = (dir.path() / "run").string();
   {
      segue::files::OutputFolder folder(run, {"m.json", "frame_*.png"});
      folder.write("m.json", "{}");
      folder.write("frame_phase_0.50.png", "x");
      folder.write("frame_.png", "y");
      folder.commit();
   }
   { // other frames replace them
      segue::files::OutputFolder folder(run, {"m.json", "frame_*.png"});
      folder.write("frame_time_1.00s.png", "z");
      folder.commit();
   }
   CHECK(names_in(run) == std::vector<std::string>{"frame_time_1.00s.png"});
   for (const char *foreign : {"frame_1.jpg", "xframe_1.png", "frame.png"}) {
      fs::remove_all(run);
      fs::create_directory(run);
      dir.write(std::string("run/") + foreign, "x");
      CHECK_THAT(message_of([&] { segue::files::check_output_folder(run, {"frame_*.png"}); }),
                 Catch::Contains(std::string("holds '") + foreign + "'"));
   }
}

TEST_CASE("files: read_input refuses FIFOs and files above the limit without reading them") {
   TempDir    dir;
   const auto fifo = (dir.path() / "fifo").string();
   REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
   CHECK(message_of([&] { segue::files::read_input(fifo, "a JSON file"); }) ==
         fifo + ": is a FIFO, not a regular file (expected a JSON file)");
   const auto big = dir.write("big.json", "");
   fs::resize_file(big, segue::files::max_input_bytes + 1); // sparse: no disk used
   CHECK_THAT(message_of([&] { segue::files::read_input(big, "a JSON file"); }),
              Catch::Contains("268435457 bytes, more than the input limit of 268435456 bytes"));
   fs::resize_file(big, 3);
   CHECK(segue::files::read_input(big, "a JSON file") == std::string(3, '\0'));
}

TEST_CASE("files: a commit sweeps old unlocked temporaries, not a live writer's") {
   TempDir    dir;
   const auto run = (dir.path() / "run").string();
   const auto an_hour_ago = fs::file_time_type::clock::now() - std::chrono::hours(1);
   // a killed writer's folder: unlocked, old
   fs::create_directory(run + ".tmp-dead00");
   fs::last_write_time(run + ".tmp-dead00", an_hour_ago);
   // a live writer's folder, made old too: its flock keeps it
   segue::files::OutputFolder live(run, {"a.txt"});
   live.write("a.txt", "live");
   std::string live_temporary;
   for (const auto &name : names_in(dir.path()))
      if (name.starts_with("run.tmp-") && name != "run.tmp-dead00")
         live_temporary = (dir.path() / name).string();
   REQUIRE(!live_temporary.empty());
   fs::last_write_time(live_temporary, an_hour_ago);
   {
      segue::files::OutputFolder other(run, {"a.txt"});
      other.write("a.txt", "other");
      other.commit();
   }
   CHECK(!fs::exists(run + ".tmp-dead00"));
   CHECK(fs::exists(live_temporary));
   live.commit(); // and the live one still commits
   CHECK(segue::files::read_input(run + "/a.txt", "a file") == "live");
}
