#pragma once
// Recursion that may go deeper than the thread's stack (an exact search along an episode of
// tens of thousands of decisions) continues on a fresh thread with a large stack of its own,
// as Rust's stacker::maybe_grow does: nothing is paid while the stack has room, and a deep
// search pays one thread start per extension. The calling thread waits, so the recursion stays
// sequential and needs no locks; an exception crosses back to the caller.
#include <cstddef>
#include <exception>
#include <functional>
#include <optional>

namespace rarl {

// Bytes left on the current thread's stack below this call (its bounds read once per thread).
size_t stack_left();

// Runs f on a new thread whose stack holds `bytes`, waits for it and rethrows what it threw.
// Throws std::runtime_error when no such thread can be made (memory).
void run_on_new_stack(size_t bytes, const std::function<void()>& f);

inline constexpr size_t kStackMargin = size_t{256} << 10;  // left for the frames below a check
inline constexpr size_t kStackExtension = size_t{256} << 20;

// f(), on this stack while at least kStackMargin of it is left, else on a new one.
template <class F>
auto with_stack_room(F&& f) -> decltype(f()) {
  if (stack_left() >= kStackMargin) return f();
  using R = decltype(f());
  std::optional<R> out;
  run_on_new_stack(kStackExtension, [&] { out.emplace(f()); });
  return std::move(*out);
}

}  // namespace rarl
