// Large buffers on transparent huge pages. segheap's work is a few passes over buffers of
// tens to hundreds of MB (a photo, its labels, a snapshot's spheres, a depth buffer), and
// first touching them a 4 KiB page at a time cost as much as the passes themselves:
// cv::imread of a 6000 x 4000 JPEG took 245 ms with 4 KiB pages and 93 ms with glibc's
// malloc putting large blocks on 2 MiB pages (bench/RESULTS.md, 2026-12-20). glibc takes that
// setting only from the environment at start (GLIBC_TUNABLES=glibc.malloc.hugetlb=1), so
// the process starts itself once more with it set.
#pragma once

namespace core {

// Re-executes this program with glibc.malloc.hugetlb=1 unless GLIBC_TUNABLES is already set
// (by the user, or by this call: so once per process tree), transparent huge pages are off,
// or the program runs under valgrind. Returns only when it does not re-execute (or exec
// fails), with nothing changed. Call first thing in main, before any thread starts.
void restart_with_huge_pages(char** argv);

}  // namespace core
