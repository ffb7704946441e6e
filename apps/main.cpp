#include <malloc.h>
#include <sys/mman.h>

#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <iostream>

#include "cli.h"

namespace {

// Each page fault costs this machine (a virtual one) about 9 us, and a
// frame's buffers (0.4-5 MB each) are above glibc's mmap threshold: they
// were mapped for each frame and unmapped after it, so every frame faulted
// its pages in afresh, and the first frame a few thousand of them (a pool
// clip: 3,500 faults, a quarter of its 30 frames' time). Kept in a heap
// that is not trimmed, the next frame reuses them; the main heap's first
// 60 MB, advised as huge pages, fault in 2 MB at a time (pose on frames puts
// its reader threads' buffers there too: apps/pose_command.cpp). The peak
// resident memory grows by a few MB (docs/benchmarks.md, "Frames through
// the command line").
void KeepFrameBuffersMapped() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  // Two blocks below the mmap threshold come from the heap one after the
  // other: 60 MB advised, room for the frames a few decoding threads hold.
  const std::size_t block_size = 30u << 20;
  void* const blocks[2] = {std::malloc(block_size), std::malloc(block_size)};
  const std::uintptr_t huge = 2u << 20;
  const auto first = reinterpret_cast<std::uintptr_t>(blocks[0]);
  const auto second = reinterpret_cast<std::uintptr_t>(blocks[1]);
  if (first && second > first) {
    const std::uintptr_t begin = (first + huge - 1) / huge * huge,
                         end = (second + block_size) / huge * huge;
    // Advice only: a kernel without transparent huge pages ignores it.
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
  for (void* block : blocks) std::free(block);  // back to the heap's top, untouched
}

}  // namespace

int main(int argc, char** argv) {
  // A reader that goes away (`dockbench ... | head`) is a failed write to
  // report and roll back, not a signal that kills the run between staging
  // and commit and leaves staged files behind.
  std::signal(SIGPIPE, SIG_IGN);
  KeepFrameBuffersMapped();
  return dockbench::RunDockbench(argc, argv, std::cout, std::cerr);
}
