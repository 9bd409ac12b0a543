#include "util/deep_stack.hpp"

#include <pthread.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace rarl {
namespace {

// The lowest usable address of this thread's stack (stacks grow down on every target of rarl).
thread_local uintptr_t stack_floor = 0;

uintptr_t here() {
  return reinterpret_cast<uintptr_t>(__builtin_frame_address(0));
}

uintptr_t read_floor() {
  pthread_attr_t attr;
  void* low = nullptr;
  size_t size = 0;
  if (pthread_getattr_np(pthread_self(), &attr) == 0) {
    pthread_attr_getstack(&attr, &low, &size);
    size_t guard = 0;
    pthread_attr_getguardsize(&attr, &guard);
    pthread_attr_destroy(&attr);
    return reinterpret_cast<uintptr_t>(low) + guard;
  }
  // Unknown bounds: assume the smallest common default, 1 MiB below here.
  return here() - (size_t{1} << 20);
}

struct Job {
  const std::function<void()>* f;
  size_t bytes;
  std::exception_ptr error;
};

void* run_job(void* p) {
  auto* job = static_cast<Job*>(p);
  // The new thread knows its own stack: no need to ask the system.
  stack_floor = here() - job->bytes + (size_t{64} << 10);
  try {
    (*job->f)();
  } catch (...) {
    job->error = std::current_exception();
  }
  return nullptr;
}

}  // namespace

size_t stack_left() {
  if (stack_floor == 0) stack_floor = read_floor();
  const uintptr_t sp = here();
  return sp > stack_floor ? sp - stack_floor : 0;
}

void run_on_new_stack(size_t bytes, const std::function<void()>& f) {
  Job job{&f, bytes, nullptr};
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, bytes);
  pthread_t thread;
  const int rc = pthread_create(&thread, &attr, run_job, &job);
  pthread_attr_destroy(&attr);
  if (rc != 0)
    throw std::runtime_error("cannot start a thread with a " + std::to_string(bytes >> 20) + " MiB stack for a deep search: " +
                             std::strerror(rc));
  pthread_join(thread, nullptr);
  if (job.error) std::rethrow_exception(job.error);
}

}  // namespace rarl
