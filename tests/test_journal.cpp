// The service's write-ahead log on its own (serve/journal.hpp), replayed into a plain model of
// the sessions: kept records come back in order, however many and however many writers;
// snapshots bound what a restart reads; a torn tail is cut and nothing else; a record that cannot
// be applied, or does not read, refuses the start and leaves the folder as it was; a write the
// disk refuses keeps nothing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "serve/journal.hpp"
#include "temp_folder.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;

// What the records say: each open session's policy and actions, as the service would hold them.
struct Model {
  std::map<std::string, std::vector<std::string>> sessions;
  size_t applied = 0;

  void apply(const Json& r) {
    const std::string op = r.at("op"), id = r.at("session");
    if (op == "create") {
      if (r.at("policy") == "missing") throw Refused{404, "session '" + id + "' is of the run 'missing', which is not served"};
      sessions[id] = {r.at("policy").get<std::string>()};
    } else if (op == "action") {
      sessions.at(id).push_back(r.at("agent").get<std::string>() + ":" + r.at("action").get<std::string>());
    } else {
      sessions.erase(id);
    }
    ++applied;
  }
};

Journal::Apply into(Model& m) {
  return [&m](const Json& r) { m.apply(r); };
}

Json create(const std::string& id, const std::string& policy = "gearbox") {
  return {{"op", "create"}, {"session", id}, {"policy", policy}};
}
Json action(const std::string& id, int n) { return {{"op", "action"}, {"session", id}, {"agent", "human"}, {"action", fmt::format("start:{}", n)}}; }
Json close(const std::string& id) { return {{"op", "delete"}, {"session", id}}; }

fs::path fresh(const std::string& name) {
  const fs::path dir = testing::temp_root() / name;
  fs::remove_all(dir);
  return dir;
}

// Every file of a folder, with its bytes.
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    out[e.path().filename().string()].assign(std::istreambuf_iterator<char>(in), {});
  }
  return out;
}

// A model made by applying the records in memory, to compare a replay with.
Model expected_after(const std::vector<Json>& records) {
  Model m;
  for (const Json& r : records) m.apply(r);
  return m;
}

// A journal in `dir` with `records` kept, closed again.
void write_journal(const fs::path& dir, const std::vector<Json>& records) {
  Model m;
  Journal j(dir, {}, into(m));
  for (const Json& r : records) j.append(r);
}

// What opening the journal in `dir` refuses with; nothing if it opens.
std::optional<InputError> opening_error(const fs::path& dir) {
  try {
    Model m;
    Journal j(dir, {}, into(m));
  } catch (const InputError& e) {
    return e;
  }
  return std::nullopt;
}

// Opened again, the journal gives exactly the sessions `records` leave, with no torn tail.
void expect_replays_to(const fs::path& dir, const std::vector<Json>& records) {
  Model back;
  Journal j(dir, {}, into(back));
  EXPECT_EQ(back.sessions, expected_after(records).sessions);
  EXPECT_EQ(j.stats().torn_bytes, 0u);
}

TEST(Journal, KeptRecordsComeBackInOrder) {
  const fs::path dir = fresh("journal_order");
  std::vector<Json> records = {create("a"), create("b"), action("a", 1), action("b", 2), action("a", 3), close("b"), create("c")};
  {
    Model m;
    Journal j(dir, {}, into(m));
    EXPECT_EQ(m.applied, 0u);
    for (const Json& r : records) j.append(r);
    EXPECT_EQ(j.stats().appended, records.size());
  }
  Model back;
  Journal j(dir, {}, into(back));
  EXPECT_EQ(back.sessions, expected_after(records).sessions);
  EXPECT_EQ(j.stats().replayed, records.size());
  EXPECT_EQ(j.stats().torn_bytes, 0u);
}

// A journal of many megabytes (the old reader stopped at 1 MiB and the service then refused to
// start on its own journal) is read whole, streaming.
TEST(Journal, AJournalOfManyMegabytesIsReadWhole) {
  const fs::path dir = fresh("journal_large");
  fs::create_directories(dir);
  std::vector<Json> records;
  {
    std::ofstream out(dir / "journal.jsonl");
    for (int s = 0; s < 400; ++s) {
      const std::string id = fmt::format("{:032x}", s);
      records.push_back(create(id));
      for (int i = 0; i < 100; ++i) records.push_back(action(id, i));
      if (s % 2) records.push_back(close(id));
    }
    for (const Json& r : records) out << r.dump() << "\n";
  }
  ASSERT_GT(fs::file_size(dir / "journal.jsonl"), 3u << 20);
  Model back;
  Journal j(dir, {}, into(back));
  EXPECT_EQ(j.stats().replayed, records.size());
  EXPECT_EQ(back.sessions, expected_after(records).sessions);
}

// Eight threads appending at once share writes; every record is kept, each thread's in its order.
TEST(Journal, WritersAtOnceAllKept) {
  const fs::path dir = fresh("journal_writers");
  constexpr int kThreads = 8, kEach = 300;
  {
    Model m;
    Journal j(dir, {}, into(m));
    std::vector<std::thread> writers;
    for (int t = 0; t < kThreads; ++t)
      writers.emplace_back([&, t] {
        const std::string id = fmt::format("s{}", t);
        j.append(create(id));
        for (int i = 0; i < kEach; ++i) j.append(action(id, i));
      });
    for (auto& w : writers) w.join();
    EXPECT_EQ(j.stats().appended, static_cast<uint64_t>(kThreads * (kEach + 1)));
  }
  Model back;
  Journal j(dir, {}, into(back));
  ASSERT_EQ(back.sessions.size(), static_cast<size_t>(kThreads));
  for (const auto& [id, actions] : back.sessions) {
    ASSERT_EQ(actions.size(), kEach + 1u) << id;
    for (int i = 0; i < kEach; ++i) EXPECT_EQ(actions[i + 1], fmt::format("human:start:{}", i)) << id;
  }
}

// Past `compact_bytes` a snapshot replaces the files behind it: a restart reads the open sessions
// and the records since, not the whole history, and ends where the history ends.
TEST(Journal, SnapshotsBoundWhatARestartReads) {
  const fs::path dir = fresh("journal_snapshots");
  JournalOptions o;
  o.compact_bytes = 4096;
  std::vector<Json> records;
  for (int round = 0; round < 40; ++round) {
    const std::string id = fmt::format("r{}", round);
    records.push_back(create(id));
    for (int i = 0; i < 20; ++i) records.push_back(action(id, i));
    if (round % 4 != 3) records.push_back(close(id));  // one session in four stays open
  }
  uint64_t snapshots = 0;
  {
    Model m;
    Journal j(dir, o, into(m));
    for (const Json& r : records) j.append(r);
    snapshots = j.stats().snapshots;
    EXPECT_LE(j.stats().file_bytes, o.compact_bytes + 200);
  }
  EXPECT_GT(snapshots, 10u);
  const auto files = contents(dir);
  EXPECT_EQ(files.size(), 2u);  // the snapshot and the current file
  EXPECT_TRUE(files.count("snapshot.jsonl"));
  EXPECT_TRUE(files.count(fmt::format("journal.{}.jsonl", snapshots)));
  Model back;
  Journal j(dir, o, into(back));
  EXPECT_EQ(back.sessions, expected_after(records).sessions);
  EXPECT_EQ(back.sessions.size(), 10u);
  EXPECT_LT(j.stats().replayed, records.size() / 2);
  // And it goes on from there: a record after the restart comes back too.
  j.append(action("r3", 99));
  Model again;
  Journal k(dir, o, into(again));
  EXPECT_EQ(again.sessions.at("r3").back(), "human:start:99");
}

// A crash between a snapshot's steps: the next file made but the snapshot not yet renamed (both
// files replayed), or the snapshot renamed but the old file not yet removed (it is not replayed
// again, and goes).
TEST(Journal, ACrashBetweenASnapshotsStepsLosesNothing) {
  const fs::path dir = fresh("journal_snapshot_crash");
  JournalOptions o;
  o.compact_bytes = 1000;
  std::vector<Json> records = {create("a")};
  for (int i = 0; i < 30; ++i) records.push_back(action("a", i));
  {
    Model m;
    Journal j(dir, o, into(m));
    for (const Json& r : records) j.append(r);
    ASSERT_GE(j.stats().snapshots, 1u);
  }
  const uint64_t g = [&] {
    Model m;
    return Journal(dir, o, into(m)).stats().generation;
  }();
  // The old file back, as if its removal had not happened: the snapshot already holds it.
  { std::ofstream(dir / (g == 1 ? "journal.jsonl" : fmt::format("journal.{}.jsonl", g - 1))) << action("a", 500).dump() << "\n"; }
  // An empty next file, as if made just before a crash.
  { std::ofstream(dir / fmt::format("journal.{}.jsonl", g + 1)); }
  Model back;
  Journal j(dir, o, into(back));
  EXPECT_EQ(back.sessions, expected_after(records).sessions);
  EXPECT_EQ(j.stats().generation, g + 1);
}

// A write cut short at the end of the last file was never acknowledged: it is cut off, the
// records before it kept, and appends go on after them.
TEST(Journal, ATornTailIsCutOffAndNothingElse) {
  const fs::path dir = fresh("journal_torn");
  std::vector<Json> records = {create("a"), action("a", 1)};
  write_journal(dir, records);
  const std::string torn = R"({"op": "action", "session": "a", "ag)";
  { std::ofstream(dir / "journal.jsonl", std::ios::app) << torn; }
  {
    Model back;
    Journal j(dir, {}, into(back));
    EXPECT_EQ(back.sessions, expected_after(records).sessions);
    EXPECT_EQ(j.stats().torn_bytes, torn.size());
    j.append(action("a", 2));
    records.push_back(action("a", 2));
  }
  expect_replays_to(dir, records);
}

// A whole record that does not read, or names a run not served, refuses the start: the error
// names the file and line, and not a byte of the folder changes.
TEST(Journal, ARecordThatCannotBeAppliedRefusesTheStartAndChangesNothing) {
  const fs::path dir = fresh("journal_refused");
  write_journal(dir, {create("a"), create("b", "missing"), action("a", 1)});
  { std::ofstream(dir / "journal.jsonl", std::ios::app) << R"({"op": "action", "sess)"; }  // and a torn tail
  const auto before = contents(dir);
  const std::optional<InputError> missing = opening_error(dir);
  ASSERT_TRUE(missing) << "a journal naming a run not served was opened";
  EXPECT_EQ(missing->where().line, 2);
  EXPECT_NE(missing->where().source.find("journal.jsonl"), std::string::npos) << missing->where().source;
  EXPECT_NE(missing->problem().find("'missing'"), std::string::npos) << missing->problem();
  EXPECT_EQ(contents(dir), before);

  const fs::path garbled = fresh("journal_garbled");
  fs::create_directories(garbled);
  { std::ofstream(garbled / "journal.jsonl") << create("a").dump() << "\nnot json\n" << action("a", 1).dump() << "\n"; }
  const auto garbled_before = contents(garbled);
  const std::optional<InputError> damaged = opening_error(garbled);
  ASSERT_TRUE(damaged) << "a journal with a damaged record was opened";
  EXPECT_EQ(damaged->where().line, 2);
  EXPECT_EQ(contents(garbled), garbled_before);
}

// The disk refuses a write (here: the process's file size limit, which fails a write as a full
// disk does): append throws, the file is cut back to its last whole record, and once the disk
// takes writes again the journal goes on; a restart has every kept record and not the refused one.
TEST(Journal, AWriteTheDiskRefusesKeepsNothing) {
  const fs::path dir = fresh("journal_full");
  std::vector<Json> kept = {create("a"), action("a", 1)};
  rlimit old{};
  getrlimit(RLIMIT_FSIZE, &old);
  const auto previous = signal(SIGXFSZ, SIG_IGN);
  {
    Model m;
    Journal j(dir, {}, into(m));
    for (const Json& r : kept) j.append(r);
    const auto length = fs::file_size(dir / "journal.jsonl");
    rlimit tight = old;
    tight.rlim_cur = length + 10;  // room for part of the next record, not all of it
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &tight), 0);
    EXPECT_THROW(j.append(action("a", 2)), JournalError);
    EXPECT_THROW(j.append(action("a", 3)), JournalError);
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &old), 0);
    EXPECT_EQ(fs::file_size(dir / "journal.jsonl"), length);
    EXPECT_EQ(j.stats().failed, 2u);
    j.append(action("a", 4));
    kept.push_back(action("a", 4));
  }
  signal(SIGXFSZ, previous);
  expect_replays_to(dir, kept);
}

// A folder it may not write: a located error, not a crash (as root, the check is made as nobody).
TEST(Journal, AFolderItMayNotWriteIsALocatedError) {
  const fs::path dir = fresh("journal_readonly");
  write_journal(dir, {create("a")});
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                           fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(dir / "journal.jsonl", fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  const bool root = geteuid() == 0;
  if (root) {
    ASSERT_EQ(seteuid(65534), 0);
  }
  const std::optional<InputError> refused = opening_error(dir);
  if (root) {
    ASSERT_EQ(seteuid(0), 0);
  }
  fs::permissions(dir, fs::perms::owner_all);
  ASSERT_TRUE(refused) << "a journal it may not write was opened";
  EXPECT_NE(refused->problem().find("cannot write the journal"), std::string::npos) << refused->problem();
}

}  // namespace
}  // namespace rarl
