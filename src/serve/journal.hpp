#pragma once
// The service's write-ahead log of accepted changes. A change is one JSON object (a record):
//   {"op": "create", "session", "policy", "owner"}   a session opened ("owner": its token's name)
//   {"op": "action", "session", "agent", "action"}   an action applied
//   {"op": "delete" | "expire", "session"}           a session closed by a client or for idleness
// append() returns once the record is on the disk (written and fdatasync'ed), and the service
// changes its memory only after that: a reply means the change is kept, and a write the disk
// refuses (JournalError) keeps nothing — the file is cut back to its last whole record.
//
// On disk, in the journal's folder: snapshot.jsonl, the sessions open at some moment with the
// actions applied to each (written to a temporary name and renamed), and the records since, in
// journal.jsonl, journal.1.jsonl, ... (the snapshot says which file comes after it). Once the
// current file passes `compact_bytes`, a new snapshot is written and the files behind it are
// removed: a restart reads the open sessions and at most `compact_bytes` of records, however
// long the history.
//
// Opening replays every kept record in order, streaming (no size limit). A torn tail — the
// last record of the last file cut short by a crash, never acknowledged — is cut off; any other
// record that does not read, or that the service cannot apply (a run not served this time), is
// an InputError naming its file and line, and the folder is left exactly as it was.
#include <sys/types.h>

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/json.hpp"
#include "util/input_error.hpp"

namespace rarl {

// The disk refused a record (full, read-only, an I/O error): nothing of it is kept.
class JournalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct JournalOptions {
  uint64_t compact_bytes = 8u << 20;  // a snapshot once the current file is this long
};

// What opening found and what the journal has done since, for the start-up lines and /metrics.
struct JournalStats {
  uint64_t replayed = 0;      // records applied at opening
  uint64_t torn_bytes = 0;    // the torn tail cut off at opening (0: none)
  uint64_t appended = 0;      // records kept since
  uint64_t failed = 0;        // records the disk refused
  uint64_t snapshots = 0;     // snapshots written since opening
  uint64_t generation = 0;    // the current file's number
  uint64_t file_bytes = 0;    // its length
};

class Journal {
 public:
  // Applies one replayed record; throws (Refused, std::exception) when it cannot.
  using Apply = std::function<void(const Json& record)>;

  // Opens the journal in `dir` (created if missing) and replays it into `apply`. InputError
  // when a record does not read or apply, or the folder cannot be written.
  Journal(const std::filesystem::path& dir, const JournalOptions& options, const Apply& apply);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // Keeps `record` (one of the four above) for good before returning; JournalError when the
  // disk refuses it. Threads appending at once share one write and one fdatasync.
  void append(Json record);

  JournalStats stats() const;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  struct Batch;
  // A session as the snapshot keeps it.
  struct Kept {
    std::string policy, owner, product;
    std::vector<std::pair<std::string, std::string>> actions;  // (agent, action)
  };

  void replay(const Apply& apply);
  void keep(const Json& record);  // into `kept_`
  void flush(Batch& batch);       // the leader's write, outside the lock
  bool write_snapshot();          // false when the disk refused it (nothing changed then)
  std::filesystem::path file_of(uint64_t generation) const;

  std::filesystem::path dir_;
  JournalOptions options_;
  // The writing thread's own (one at a time: flushing_); stats_ shows copies.
  int fd_ = -1;
  uint64_t generation_ = 0, file_bytes_ = 0;  // the current file's number and length
  uint64_t next_compaction_ = 0;              // file length at which the next snapshot is tried
  bool broken_ = false;           // a failed write could not be cut back: refuse every record
  std::unordered_map<std::string, Kept> kept_;  // the sessions open, as of the last kept record

  mutable std::mutex mutex_;
  std::condition_variable flushed_;
  std::shared_ptr<Batch> open_batch_;  // records waiting for the next write
  bool flushing_ = false;
  JournalStats stats_;
};

}  // namespace rarl
