// Keeping freed memory mapped between scans, for a process that runs the odometry.
//
// Each scan allocates and frees a few megabytes of buffers (the filtered cloud, the grids, the
// normals, the correspondences). With glibc's defaults, buffers above its mmap threshold are
// mapped and unmapped on every scan, and freed memory at the top of the heap is returned to
// the system, so the next scan pays a page fault for every 4 kB it touches again: about a
// tenth of the per-scan time on the simulated suite. A program that calls Odometry::AddScan
// at a steady rate can call this once at start-up; the library itself never changes the
// process's allocator.
#pragma once

namespace ealio::lio {

// Serves allocations of up to 32 MB from the heap and keeps up to 256 MB of freed heap memory
// mapped. Returns false where the C library offers no such setting (not glibc) or refuses it.
bool RetainFreedMemory();

}  // namespace ealio::lio
