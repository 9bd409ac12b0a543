#include "serve/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

namespace rarl {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSnapshot = "snapshot.jsonl";
constexpr const char* kSnapshotTemp = "snapshot.jsonl.tmp";

std::string error_text(int err) { return std::strerror(err); }

// A folder's entries made durable (a file created, renamed or removed in it).
bool sync_dir(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

bool write_all(int fd, const char* data, size_t size, int& err) {
  for (size_t done = 0; done < size;) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      err = errno;
      return false;
    }
    done += static_cast<size_t>(n);
  }
  return true;
}

std::string dump(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

// Calls on_line(text, line number) for each line of `file` that ends in '\n', streaming; returns
// the length of those lines (where a last line without its '\n' begins).
template <class OnLine>
uint64_t each_line(const fs::path& file, const OnLine& on_line) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file.string(), 0, 0}, "cannot read the journal: " + error_text(errno));
  std::string line;
  uint64_t whole = 0;
  int number = 0;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no '\n' after it: not a whole record
    ++number;
    on_line(line, number);
    whole += line.size() + 1;
  }
  if (in.bad()) throw InputError({file.string(), number + 1, 0}, "cannot read the journal: " + error_text(errno));
  return whole;
}

Json parse_record(const std::string& line, const Location& where) {
  Json j = Json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object())
    throw InputError(where, "this journal record is not a JSON object",
                     "expected the journal rarl wrote; a damaged record other than a torn last one is not repaired");
  return j;
}

}  // namespace

struct Journal::Batch {
  std::string bytes;
  std::vector<Json> records;
  bool done = false;
  std::string error;  // why the disk refused it; empty when kept
};

fs::path Journal::file_of(uint64_t generation) const {
  return dir_ / (generation == 0 ? std::string("journal.jsonl") : fmt::format("journal.{}.jsonl", generation));
}

Journal::Journal(const fs::path& dir, const JournalOptions& options, const Apply& apply) : dir_(dir), options_(options) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw InputError({dir_.string(), 0, 0}, "cannot create the journal's folder: " + ec.message(), "expected a folder rarl may write to");
  try {
    replay(apply);
  } catch (const fs::filesystem_error& e) {
    throw InputError({dir_.string(), 0, 0}, std::string("cannot read the journal: ") + e.code().message(),
                     "expected a folder rarl may read and write");
  }
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::keep(const Json& r) {
  const std::string& op = r.at("op").get_ref<const std::string&>();
  const std::string& id = r.at("session").get_ref<const std::string&>();
  if (op == "create") {
    kept_[id] = Kept{r.at("policy").get<std::string>(), r.value("owner", std::string()), r.value("product", std::string()), {}};
  } else if (op == "action") {
    kept_.at(id).actions.emplace_back(r.at("agent").get<std::string>(), r.at("action").get<std::string>());
  } else {
    kept_.erase(id);
  }
}

void Journal::replay(const Apply& apply) {
  // Every record is applied, then kept; a failure names where it is and leaves the folder alone.
  const auto take = [&](const Json& record, const Location& where) {
    try {
      const auto op = record.find("op");
      const auto id = record.find("session");
      if (op == record.end() || !op->is_string() || id == record.end() || !id->is_string())
        throw std::runtime_error("a record needs \"op\" and \"session\"");
      const std::string& name = op->get_ref<const std::string&>();
      if (name != "create" && name != "action" && name != "delete" && name != "expire")
        throw std::runtime_error("unknown op '" + name + "'");
      apply(record);
      keep(record);
    } catch (const InputError& e) {  // an action the kind cannot read
      throw InputError(where, "the service cannot apply this record: " + e.problem(), "expected the journal rarl wrote");
    } catch (const Refused& r) {
      throw InputError(where, "the service cannot apply this record: " + r.message,
                       "expected the runs the journal's sessions use to be served (pass each run folder), or start "
                       "without the journal (move its folder away) to lose its sessions");
    } catch (const std::exception& e) {
      throw InputError(where, std::string("the service cannot apply this record: ") + e.what(),
                       "expected the journal rarl wrote");
    }
    ++stats_.replayed;
  };

  uint64_t first = 0;  // the first file after the snapshot
  const fs::path snapshot = dir_ / kSnapshot;
  if (fs::exists(snapshot)) {
    bool ended = false;
    size_t sessions = 0;
    each_line(snapshot, [&](const std::string& line, int number) {
      const Location where{snapshot.string(), number, 0};
      const Json j = parse_record(line, where);
      if (number == 1) {
        if (!j.contains("generation") || !j["generation"].is_number_unsigned())
          throw InputError(where, "the snapshot does not begin with its generation", "expected the snapshot rarl wrote");
        first = j["generation"].get<uint64_t>();
      } else if (j.contains("end")) {
        ended = j["end"] == sessions;
      } else {
        Json create = {{"op", "create"}, {"session", j.value("session", Json())}, {"policy", j.value("policy", Json())}};
        if (j.contains("owner")) create["owner"] = j["owner"];
        if (j.contains("product")) create["product"] = j["product"];
        take(create, where);
        for (const Json& a : j.value("actions", Json::array())) {
          if (!a.is_array() || a.size() != 2) throw InputError(where, "an action of the snapshot is not [AGENT, ACTION]");
          take({{"op", "action"}, {"session", create["session"]}, {"agent", a[0]}, {"action", a[1]}}, where);
        }
        ++sessions;
      }
    });
    // It was written under another name and renamed once whole, so an unfinished one is damage.
    if (!ended) throw InputError({snapshot.string(), 0, 0}, "the snapshot does not end", "expected the snapshot rarl wrote");
  }
  uint64_t last = first;
  uint64_t whole = 0, length = 0;  // the last file's whole records, and its length
  for (uint64_t g = first; fs::exists(file_of(g)); ++g) {
    last = g;
    const fs::path file = file_of(g);
    whole = each_line(file, [&](const std::string& line, int number) {
      const Location where{file.string(), number, 0};
      take(parse_record(line, where), where);
    });
    length = fs::file_size(file);
    // Only the last file can end in a torn record: the files before it were closed whole.
    if (whole != length && fs::exists(file_of(g + 1)))
      throw InputError({file.string(), 0, 0}, "the journal's file ends in a record cut short, yet a later file follows",
                       "expected the journal rarl wrote");
  }

  // Replayed whole: now the folder may change. The torn tail goes (it was never acknowledged:
  // a reply waits for its record's fdatasync), and files the snapshot already holds.
  const fs::path current = file_of(last);
  fd_ = ::open(current.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError({current.string(), 0, 0}, "cannot write the journal: " + error_text(errno), "expected a folder rarl may write to");
  if (whole != length) {
    if (::ftruncate(fd_, static_cast<off_t>(whole)) != 0 || ::fsync(fd_) != 0)
      throw InputError({current.string(), 0, 0}, "cannot cut off the journal's torn last record: " + error_text(errno));
    stats_.torn_bytes = length - whole;
  }
  for (uint64_t g = first; g-- > 0 && fs::exists(file_of(g));) fs::remove(file_of(g));
  fs::remove(dir_ / kSnapshotTemp);
  sync_dir(dir_);
  stats_.generation = generation_ = last;
  stats_.file_bytes = file_bytes_ = whole;
  next_compaction_ = options_.compact_bytes;  // a file already past it is compacted at the first append
}

void Journal::append(Json record) {
  const std::string line = dump(record) + "\n";
  std::unique_lock lock(mutex_);
  if (broken_) throw JournalError("the journal could not be cut back after a failed write; restart the service");
  if (!open_batch_) open_batch_ = std::make_shared<Batch>();
  const std::shared_ptr<Batch> mine = open_batch_;
  mine->bytes += line;
  mine->records.push_back(std::move(record));
  while (!mine->done) {
    if (flushing_) {
      flushed_.wait(lock);
      continue;
    }
    // No write is under way, so ours is in the open batch: this thread writes it for all in it.
    const std::shared_ptr<Batch> batch = std::move(open_batch_);
    open_batch_.reset();
    flushing_ = true;
    lock.unlock();
    flush(*batch);
    lock.lock();
    flushing_ = false;
    batch->done = true;
    (batch->error.empty() ? stats_.appended : stats_.failed) += batch->records.size();
    flushed_.notify_all();
  }
  if (!mine->error.empty()) throw JournalError(mine->error);
}

void Journal::flush(Batch& batch) {
  // Only the writing thread reaches here (flushing_): fd_, kept_ and the file's number and
  // length are its own; stats_ is read by others under the lock, and updated here under it.
  int err = 0;
  if (!write_all(fd_, batch.bytes.data(), batch.bytes.size(), err) || (::fdatasync(fd_) != 0 && ((err = errno), true))) {
    batch.error = "the disk refused the journal's record (" + error_text(err) + ")";
    // Cut back to the last whole record, so what is written next starts a line of its own.
    const bool cut = ::ftruncate(fd_, static_cast<off_t>(file_bytes_)) == 0;
    std::lock_guard l(mutex_);
    if (!cut) broken_ = true;
    return;
  }
  for (const Json& r : batch.records) keep(r);
  file_bytes_ += batch.bytes.size();
  bool snapshot = false;
  if (file_bytes_ >= next_compaction_) {
    snapshot = write_snapshot();
    next_compaction_ = file_bytes_ + options_.compact_bytes;  // after a refusal, tried again a file's length later
  }
  std::lock_guard l(mutex_);
  stats_.file_bytes = file_bytes_;
  stats_.generation = generation_;
  stats_.snapshots += snapshot;
}

bool Journal::write_snapshot() {
  const uint64_t generation = generation_ + 1;
  const fs::path next = file_of(generation), temp = dir_ / kSnapshotTemp;
  const int next_fd = ::open(next.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (next_fd < 0) return false;
  bool ok = sync_dir(dir_);
  // Written through stdio's buffer, a line per session in the records' format.
  if (ok) {
    std::FILE* out = std::fopen(temp.c_str(), "wb");
    ok = out != nullptr;
    if (ok) {
      const auto put = [&](const Json& line) {
        const std::string text = dump(line) + "\n";
        ok = ok && std::fwrite(text.data(), 1, text.size(), out) == text.size();
      };
      put({{"rarl_snapshot", 1}, {"generation", generation}, {"sessions", kept_.size()}});
      for (const auto& [id, s] : kept_) {
        Json actions = Json::array();
        for (const auto& [agent, action] : s.actions) actions.push_back({agent, action});
        Json line = {{"session", id}, {"policy", s.policy}, {"actions", std::move(actions)}};
        if (!s.owner.empty()) line["owner"] = s.owner;
        if (!s.product.empty()) line["product"] = s.product;
        put(line);
      }
      put({{"end", kept_.size()}});
      ok = ok && std::fflush(out) == 0 && ::fsync(fileno(out)) == 0;
      ok = (std::fclose(out) == 0) && ok;
    }
  }
  ok = ok && std::rename(temp.c_str(), (dir_ / kSnapshot).c_str()) == 0;
  if (!ok) {
    // The old snapshot and file stay as they were; the new file is empty and goes.
    ::close(next_fd);
    std::error_code ec;
    fs::remove(temp, ec);
    fs::remove(next, ec);
    return false;
  }
  // Renamed, the snapshot holds everything before `next` (appends must go there now, whether or
  // not the folder's sync below succeeds): the files behind it go.
  sync_dir(dir_);
  ::close(fd_);
  fd_ = next_fd;
  generation_ = generation;
  file_bytes_ = 0;
  std::error_code ec;
  for (uint64_t g = generation; g-- > 0 && fs::exists(file_of(g), ec);) fs::remove(file_of(g), ec);
  sync_dir(dir_);
  return true;
}

JournalStats Journal::stats() const {
  std::lock_guard l(mutex_);
  return stats_;
}

}  // namespace rarl
