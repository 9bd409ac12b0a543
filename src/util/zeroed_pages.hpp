#pragma once
// A large array of trivially copyable elements whose all-zero bytes are their empty value,
// taken straight from the kernel: zeroed for free and touched only where used (no pass that
// writes every byte first), in 2 MB pages where the kernel allows them and the array is large
// (madvise: a table of gigabytes probed at random misses the TLB at nearly every probe with
// 4 KB pages; a small one would take a whole 2 MB page at its first touch). Given back whole
// when destroyed.
#include <sys/mman.h>

#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>

namespace rarl {

template <class T>
class ZeroedPages {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  ZeroedPages() = default;
  // Throws std::bad_alloc when the kernel refuses the memory.
  explicit ZeroedPages(size_t count) : count_(count) {
    if (count == 0) return;
    bytes_ = (count * sizeof(T) + kPage - 1) / kPage * kPage;
    void* p = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    if (bytes_ >= kHugeFrom) madvise(p, bytes_, MADV_HUGEPAGE);  // a hint: without it, small pages
    data_ = static_cast<T*>(p);
  }
  ZeroedPages(ZeroedPages&& o) noexcept { swap(o); }
  ZeroedPages& operator=(ZeroedPages&& o) noexcept {
    ZeroedPages(std::move(o)).swap(*this);
    return *this;
  }
  ~ZeroedPages() {
    if (data_) munmap(data_, bytes_);
  }

  size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  T& operator[](size_t i) { return data_[i]; }
  const T& operator[](size_t i) const { return data_[i]; }
  T* begin() { return data_; }
  T* end() { return data_ + count_; }

 private:
  static constexpr size_t kPage = 4096, kHugeFrom = size_t{64} << 20;
  void swap(ZeroedPages& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(count_, o.count_);
    std::swap(bytes_, o.bytes_);
  }
  T* data_ = nullptr;
  size_t count_ = 0, bytes_ = 0;
};

}  // namespace rarl
