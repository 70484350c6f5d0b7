#pragma once
// Large buffers on transparent huge pages: the programs' buffers of tens to
// hundreds of MiB (a global search's spectra, an ingestion's strips, frames)
// are fresh memory each time, and on 4 KiB pages first touching them costs a
// page fault per page. Measured on a 1 Gpx map file: a first global fix 6.1 s
// with 4 KiB pages, 3.4 s on huge pages, and its peak RSS the same (1.4 GiB);
// ingesting a 250 Mpx VRT 15.0 -> 9.7 s. Where the kernel leaves huge pages
// to those who ask (transparent_hugepage "madvise", Debian's default), glibc's
// malloc asks when its tunable glibc.malloc.hugetlb is 1; glibc reads
// tunables only when a process starts, so the program runs itself again once
// with it added to GLIBC_TUNABLES. HOPNAV_HUGE_PAGES=0 turns this off (e.g.
// under valgrind, which does not follow the new image by default).

namespace hopnav::cli {

// Call first in main, before any thread starts. Returns only when the
// process already has the tunable, when it is turned off, or when running
// itself again failed (then it goes on as it is).
void run_with_huge_pages(char** argv);

}  // namespace hopnav::cli
