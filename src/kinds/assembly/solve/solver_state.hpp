#pragma once
// The exact solver's compact states and the tables that hold them (private to the solver:
// exact_solver.cpp, its moves and its bounds): a state packed into a few words, its hash, the
// programme's table of values and the threshold search's cache of proven intervals.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <unistd.h>

namespace rarl::solver {

// Limits of the packed state below.
constexpr int kMaxExactOps = 256;
constexpr int kRemBits = 18, kOpBits = 10;
constexpr int kMaxExactDuration = (1 << kRemBits) - 1;
constexpr int kMaxExactMistakes = (1 << 16) - 1, kMaxExactDelay = (1 << 20) - 1;
constexpr int64_t kInf = INT64_MAX / 4;

enum Kind : uint8_t { kFree = 0, kStart, kMistake, kRework, kHold, kWait };

// Thrown when the search must stop: past max_states, or nested deeper than kMaxDepth decisions
// (very long episodes: a wait lasts one time unit, so with task times in the thousands an
// episode has tens of thousands of decisions). The recursion moves to a new stack whenever the
// thread's is nearly used up (util/deep_stack.hpp), so its depth is bounded by memory, not by
// the stack the program was started with; kMaxDepth bounds that memory.
struct StateLimit {
  std::string why;
};
constexpr int kMaxDepth = 1'000'000;
constexpr int64_t kMaxPackedValue = (int64_t{1} << 29) - 1;  // either half of a robust value pair

template <int W>
struct Bits {
  uint64_t w[W] = {};
  bool test(int x) const { return (w[x >> 6] >> (x & 63)) & 1u; }
  void set(int x) { w[x >> 6] |= uint64_t{1} << (x & 63); }
  void clear(int x) { w[x >> 6] &= ~(uint64_t{1} << (x & 63)); }
  bool any() const {
    for (int i = 0; i < W; ++i)
      if (w[i]) return true;
    return false;
  }
  int count() const {
    int c = 0;
    for (int i = 0; i < W; ++i) c += std::popcount(w[i]);
    return c;
  }
  Bits operator&(const Bits& o) const {
    Bits r;
    for (int i = 0; i < W; ++i) r.w[i] = w[i] & o.w[i];
    return r;
  }
  Bits operator|(const Bits& o) const {
    Bits r;
    for (int i = 0; i < W; ++i) r.w[i] = w[i] | o.w[i];
    return r;
  }
  Bits minus(const Bits& o) const {
    Bits r;
    for (int i = 0; i < W; ++i) r.w[i] = w[i] & ~o.w[i];
    return r;
  }
  bool operator==(const Bits&) const = default;
  template <class F>
  void each(F f) const {
    for (int i = 0; i < W; ++i)
      for (uint64_t b = w[i]; b; b &= b - 1) f(i * 64 + std::countr_zero(b));
  }
};

struct Job {
  uint8_t kind = kFree;
  int16_t op = -1;
  int32_t rem = 0;
  bool operator==(const Job&) const = default;
};

// One decision state. `pending` marks the simultaneous-turns node where the robot has chosen
// and the human chooses knowing it, judged on the state at the start of the instant.
template <int W>
struct State {
  Bits<W> done, bad;  // bad: defective (also while being reworked)
  Job r, h;
  int k = 0, d = 0, held = -1;
  bool pending = false, open0 = false, free_wait = false;
};

template <int W>
struct Key {
  uint64_t done[W], bad[W], agents, misc;
  bool operator==(const Key&) const = default;
};

inline uint64_t pack_job(const Job& j) {
  return uint64_t{j.kind} | (static_cast<uint64_t>(j.op + 1) << 3) | (static_cast<uint64_t>(j.rem) << (3 + kOpBits));
}
template <int W>
Key<W> pack(const State<W>& s) {
  Key<W> k;
  for (int i = 0; i < W; ++i) k.done[i] = s.done.w[i], k.bad[i] = s.bad.w[i];
  k.agents = pack_job(s.r) | (pack_job(s.h) << 32);
  k.misc = static_cast<uint64_t>(s.k) | (static_cast<uint64_t>(s.d) << 16) | (static_cast<uint64_t>(s.held + 1) << 36) |
           (uint64_t{s.pending} << 47) | (uint64_t{s.open0} << 48) | (uint64_t{s.free_wait} << 49);
  return k;
}

template <int W>
size_t hash_of(const Key<W>& k) {
  uint64_t h = 0x9E3779B97F4A7C15ull;
  auto mix = [&h](uint64_t v) {
    h ^= v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    h *= 0xBF58476D1CE4E5B9ull;
  };
  for (int i = 0; i < W; ++i) mix(k.done[i]), mix(k.bad[i]);
  mix(k.agents);
  mix(k.misc);
  return static_cast<size_t>(h ^ (h >> 29));
}

inline double physical_memory() {
  static const double bytes = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  return bytes;
}

// Open addressing, linear probing. An entry whose value depended on a state still being
// computed higher up (a cycle of idle time) is released rather than memoised, and computed
// again when met later.
template <int W>
class Table {
 public:
  enum Mark : uint8_t { kEmpty = 0, kWorking, kDone, kReleased };
  struct Entry {
    Key<W> key;
    int64_t value;
    int32_t depth;
    Mark mark;
  };

  // Nothing is allocated until the first state: a solver holds two tables and most searches
  // use one (and a small block allocated early changes how glibc serves the big ones later).
  explicit Table(int64_t max_states) : max_states_(max_states) {}

  Entry& find(const Key<W>& k) { return slots_[slot_of(k)]; }
  Entry& insert(const Key<W>& k) {
    // Grown at three quarters full: the table holds a state in 1.33 to 2.67 entries (2 to 4 at
    // half full), and linear probing stays short: bench_assembly's RobustSolve/1 took 367 ms
    // at half full and 218 ms so (less memory to fault in), the other two the same.
    if (4 * static_cast<size_t>(used_ + 1) > 3 * slots_.size()) grow(slots_.empty() ? size_t{1} << 12 : slots_.size() * 2);
    Entry& e = find(k);
    if (e.mark == kEmpty) {
      if (used_ >= max_states_) throw StateLimit{fmt::format("more than {} states: the exact programme stopped", max_states_)};
      ++used_;
      e.key = k;
      e.mark = kReleased;
    }
    return e;
  }
  int64_t used() const { return used_; }
  bool full() const { return used_ >= max_states_; }
  // The entry of a state already in the table, else null (nothing is inserted).
  const Entry* lookup(const Key<W>& k) const {
    if (slots_.empty()) return nullptr;
    const Entry& e = slots_[slot_of(k)];
    return e.mark == kEmpty ? nullptr : &e;
  }

 private:
  // The slot holding k, or the empty one where it would go.
  size_t slot_of(const Key<W>& k) const {
    size_t i = hash_of(k) & mask_;
    while (slots_[i].mark != kEmpty && !(slots_[i].key == k)) i = (i + 1) & mask_;
    return i;
  }

  void grow(size_t capacity) {
    // The old table and the new one live side by side while it grows: refuse to take more
    // than 3/4 of the machine's memory rather than be killed by the system for it.
    const double bytes = static_cast<double>(capacity + slots_.size()) * sizeof(Entry);
    if (bytes > 0.75 * physical_memory())
      throw StateLimit{fmt::format("{} states would take {:.1f} GB, more than this machine's memory allows: the exact programme stopped",
                                   used_, bytes / 1e9)};
    std::vector<Entry> old = std::move(slots_);
    slots_.assign(capacity, Entry{});
    mask_ = capacity - 1;
    for (const Entry& e : old)
      if (e.mark != kEmpty) find(e.key) = e;
  }

  std::vector<Entry> slots_;
  size_t mask_ = 0;
  int64_t used_ = 0;
  int64_t max_states_;
};

// The threshold search's memory of what it has proven: each state's interval, held by open
// addressing where a state lies within kWindow entries of its hash's. It grows as a Table does,
// at three quarters full, until it has room for the state limit; then a state new to it whose
// window is full takes the place of an entry there that the question being asked has not used,
// the one cheapest to prove again (as chess programs keep their transposition tables: were the
// entries of earlier questions kept for their cost, they would fill the cache and the question
// being asked would thrash in what is left). It holds only proven facts, so one given up costs
// time, never a wrong answer, and a search can go on past the limit.
template <int W>
class Cache {
 public:
  struct Entry {
    Key<W> key;
    int64_t value;      // the interval
    uint32_t work;      // states met below it (capped): what giving it up would cost
    uint16_t question;  // the question that last used it (modulo 2^16)
    uint8_t used;
  };

  // Room for `states` as a Table holds them: up to three quarters of its entries used.
  explicit Cache(int64_t states) : capacity_(std::bit_ceil(static_cast<uint64_t>(std::max<int64_t>(states, 1)) * 4 / 3 + 1)) {}

  Entry* find(const Key<W>& k) {
    if (slots_.empty()) return nullptr;
    for (size_t i = hash_of(k) & mask_, n = 0; n < kWindow; ++n, i = (i + 1) & mask_) {
      Entry& e = slots_[i];
      if (!e.used) return nullptr;  // nothing is ever removed, so k would lie before it
      if (e.key == k) {
        e.question = question_;
        return &e;
      }
    }
    return nullptr;
  }
  // Where find(k) will look, brought toward the cache (a search looks up several children at once).
  void prefetch(const Key<W>& k) const {
    if (!slots_.empty()) __builtin_prefetch(&slots_[hash_of(k) & mask_]);
  }
  // A new question begins: the entries it does not use age.
  void next_question() { ++question_; }
  // k's entry; `fresh` says it is new (its value is the caller's to set).
  Entry& insert(const Key<W>& k, bool& fresh) {
    if (Entry* e = find(k)) {
      fresh = false;
      return *e;
    }
    fresh = true;
    if (slots_.size() < capacity_ && 4 * (held_ + 1) > 3 * slots_.size()) grow(slots_.empty() ? size_t{1} << 12 : slots_.size() * 2);
    Entry& e = place(k);
    e.key = k, e.work = 0, e.question = question_, e.used = 1;
    return e;
  }

 private:
  static constexpr size_t kWindow = 16;
  // The first empty entry of k's window; else, of those the question being asked has not
  // used, the one cheapest to prove again, its work discounted by a sixteenth for each
  // question since it was used; else the cheapest of the question's own.
  Entry& place(const Key<W>& k) {
    Entry* victim = nullptr;
    uint64_t cheapest = UINT64_MAX;
    for (size_t i = hash_of(k) & mask_, n = 0; n < kWindow; ++n, i = (i + 1) & mask_) {
      Entry& e = slots_[i];
      if (!e.used) {
        ++held_;
        return e;
      }
      const int age = static_cast<uint16_t>(question_ - e.question);
      const uint64_t cost = age == 0 ? (uint64_t{1} << 32) + e.work : age > 8 ? 0 : e.work >> (4 * (age - 1));
      if (cost < cheapest) victim = &e, cheapest = cost;
    }
    return *victim;
  }
  void grow(size_t capacity) {
    const double bytes = static_cast<double>(capacity + slots_.size()) * sizeof(Entry);
    if (bytes > 0.75 * physical_memory()) {
      capacity_ = slots_.size();  // no more room: replace from now on
      return;
    }
    std::vector<Entry> old = std::move(slots_);
    slots_.assign(capacity, Entry{});
    mask_ = capacity - 1;
    held_ = 0;
    for (const Entry& e : old)
      if (e.used) {
        Entry& n = place(e.key);
        if (!n.used || n.work < e.work) n = e;
      }
  }

  std::vector<Entry> slots_;
  size_t mask_ = 0, held_ = 0, capacity_;
  uint16_t question_ = 0;
};

}  // namespace rarl::solver
