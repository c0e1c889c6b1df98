// The replacements of operator new and delete behind LimitMalloc. Every unaligned and aligned
// form is replaced, so that each block is freed by the allocator that made it (ASan checks).
// backtrace() allocates nothing once loaded (the guard's constructor loads it), so the attribution
// to Ipopt does not count itself.
#include "limit_malloc.h"

#include <execinfo.h>
#include <link.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>

namespace rmpc::testing {
namespace {

std::atomic<long> g_live_blocks{0};
std::atomic<bool> g_alive{false};   // a guard exists (one at a time)
std::atomic<bool> g_active{false};  // and counts
std::atomic<bool> g_ignore_ipopt{false};
std::atomic<long> g_allocations{0};
std::atomic<long> g_max_allocations{-1};

// The address ranges of libipopt's loaded segments, found once when a guard that ignores Ipopt
// is made; written before g_active is set and only read while it is.
constexpr int kMaxRanges = 16;
struct Range {
  std::uintptr_t begin = 0, end = 0;
};
Range g_ipopt[kMaxRanges];
int g_ipopt_ranges = 0;

int collect_ipopt(dl_phdr_info* info, std::size_t, void*) {
  if (info->dlpi_name == nullptr || std::strstr(info->dlpi_name, "libipopt") == nullptr) return 0;
  for (int i = 0; i < info->dlpi_phnum && g_ipopt_ranges < kMaxRanges; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_LOAD) continue;
    const std::uintptr_t begin = info->dlpi_addr + ph.p_vaddr;
    g_ipopt[g_ipopt_ranges++] = {begin, begin + ph.p_memsz};
  }
  return 0;
}

// Whether a frame of libipopt is on the call stack: a walk of the return addresses against its
// segments, without a lock or an allocation of its own.
bool inside_ipopt() {
  constexpr int kDepth = 128;
  void* frames[kDepth];
  const int n = backtrace(frames, kDepth);
  for (int i = 0; i < n; ++i) {
    const auto pc = reinterpret_cast<std::uintptr_t>(frames[i]);
    for (int r = 0; r < g_ipopt_ranges; ++r)
      if (pc >= g_ipopt[r].begin && pc < g_ipopt[r].end) return true;
  }
  return false;
}

void count_allocation() {
  if (!g_active.load(std::memory_order_relaxed)) return;
  if (g_ignore_ipopt.load(std::memory_order_relaxed) && inside_ipopt()) return;
  if (std::getenv("RMPC_LIMIT_MALLOC_TRACE") != nullptr) {
    void* frames[32];
    backtrace_symbols_fd(frames, backtrace(frames, 32), 2);
    std::fputs("--\n", stderr);
  }
  const long n = ++g_allocations;
  const long max = g_max_allocations.load(std::memory_order_relaxed);
  if (max >= 0 && n > max) {
    std::fprintf(stderr, "LimitMalloc: allocation %ld is beyond the limit of %ld\n", n, max);
    std::abort();
  }
}

void* allocate(std::size_t n, std::size_t alignment) noexcept {
  count_allocation();
  if (n == 0) n = 1;
  void* p = alignment == 0
                ? std::malloc(n)
                : std::aligned_alloc(alignment, (n + alignment - 1) / alignment * alignment);
  if (p != nullptr) ++g_live_blocks;
  return p;
}

void release(void* p) noexcept {
  if (p == nullptr) return;
  --g_live_blocks;
  std::free(p);
}

void* allocate_or_throw(std::size_t n, std::size_t alignment) {
  if (void* p = allocate(n, alignment)) return p;
  throw std::bad_alloc();
}

}  // namespace

LimitMalloc::LimitMalloc(LimitMallocParams params) {
  if (g_alive.exchange(true)) throw std::logic_error("LimitMalloc: another guard is alive");
  if (params.ignore_ipopt) {
    g_ipopt_ranges = 0;
    dl_iterate_phdr(collect_ipopt, nullptr);
    if (g_ipopt_ranges == 0) {
      g_alive = false;
      throw std::logic_error("LimitMalloc: ignore_ipopt, but libipopt is not loaded");
    }
    inside_ipopt();  // backtrace's first call loads the unwinder, which allocates
  }
  g_allocations = 0;
  g_max_allocations = params.max_allocations;
  g_ignore_ipopt = params.ignore_ipopt;
  g_active = true;
}

LimitMalloc::~LimitMalloc() {
  g_active = false;
  g_alive = false;
}

long LimitMalloc::allocations() const {
  return g_allocations.load();
}

long live_heap_blocks() {
  return g_live_blocks.load();
}

}  // namespace rmpc::testing

using rmpc::testing::allocate;
using rmpc::testing::allocate_or_throw;
using rmpc::testing::release;

void* operator new(std::size_t n) {
  return allocate_or_throw(n, 0);
}
void* operator new[](std::size_t n) {
  return allocate_or_throw(n, 0);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return allocate(n, 0);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return allocate(n, 0);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return allocate_or_throw(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return allocate_or_throw(n, static_cast<std::size_t>(a));
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept {
  release(p);
}
void operator delete[](void* p) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  release(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  release(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  release(p);
}
