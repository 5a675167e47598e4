// Process-wide heap setting for programs that run the identification
// pipeline on long records (`bridgenav identify`, bench/identification_bench).
// It is not called by the library itself: it changes the allocator of the
// whole process, so the program decides, once, at its start.
#ifndef BRIDGENAV_IDENTIFICATION_HEAP_TUNING_H_
#define BRIDGENAV_IDENTIFICATION_HEAP_TUNING_H_

namespace bridgenav::identification {

// Keeps freed large blocks in the heap instead of returning them to the
// kernel (glibc: mmap threshold 32 MiB, trim threshold 1 GiB). Every stage of
// the pipeline allocates multi-megabyte scratch vectors (FFT buffers,
// demeaned and denoised copies, 11.5 MB per 1.44 M-sample axis); with glibc's
// defaults each one is mmapped and page-faulted (and zeroed by the kernel)
// anew. Measured (docs/identification.md, section 6):
//   - bench/identification_bench BM_FullTable2, 2 h at 200 Hz, 6 axes, one
//     thread: 5.0 -> 3.2 s CPU under load and -13% on a quiet machine when
//     it was introduced; on the loaded 2-core machine (load 6-7) of the
//     issue-6 review, 5.52 -> 4.61 s CPU in one process and 5.40 -> 5.08 s
//     (mean of two processes each).
//   - `bridgenav identify` on the ADIS16405 record (1e6 rows, section 4):
//     no difference in time within the noise of that machine (3.2-4.2 s
//     user CPU either way), 10% fewer page faults (93.5 k vs 102.8 k).
// No effect on the results. Without glibc (no <malloc.h>) it does nothing.
void KeepFreedMemoryInHeap();

}  // namespace bridgenav::identification

#endif  // BRIDGENAV_IDENTIFICATION_HEAP_TUNING_H_
