// LimitMalloc: a scoped guard that counts the program's heap allocations (every replaceable form
// of operator new, on every thread) while it lives and can limit them, in the spirit of Drake's
// test::LimitMalloc. It needs the replacements of operator new in limit_malloc.cpp: link
// rmpc::limit_malloc. One guard at a time. live_heap_blocks() counts all the program's blocks
// not yet freed, guard or no guard, to see that dropped objects give their memory back.
#pragma once

namespace rmpc::testing {

struct LimitMallocParams {
  // Beyond this many allocations the program aborts, with a message on stderr (-1: no limit).
  // Aborting rather than throwing: the allocation may come from code that cannot unwind.
  long max_allocations = -1;
  // Leaves out the allocations made while a frame of libipopt is on the call stack (Ipopt and
  // what it calls, the NLP's callbacks included), to check what the project's own code allocates
  // around a solve. The guard throws std::logic_error if libipopt is not loaded.
  bool ignore_ipopt = false;
};

class LimitMalloc {
 public:
  LimitMalloc() : LimitMalloc(LimitMallocParams{}) {}
  explicit LimitMalloc(LimitMallocParams params);  // throws std::logic_error if one is alive
  ~LimitMalloc();
  LimitMalloc(const LimitMalloc&) = delete;
  LimitMalloc& operator=(const LimitMalloc&) = delete;

  // The allocations counted since construction.
  long allocations() const;
};

// Heap blocks allocated by operator new and not yet freed, program-wide.
long live_heap_blocks();

}  // namespace rmpc::testing
