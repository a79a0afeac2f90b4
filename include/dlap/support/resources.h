/// \file
/// Memory guard: every large allocation (volume, lattice, surface, matrix) is checked first,
/// with the memory the process already holds, against a limit, so that a request too large for
/// the machine fails with a clear message instead of being killed by the system.
#ifndef DLAP_RESOURCES_H
#define DLAP_RESOURCES_H

#include <cstddef>
#include <string>

namespace dlap {

/// Physical memory of this machine in bytes (0 if unknown).
std::size_t physical_memory_bytes();

/// The limit checked by check_memory(): the value of the environment variable DLAP_MEMORY_LIMIT
/// (bytes, or a number with K, M, G or T, powers of 1024: "512M", "8G", "1.5T"), else 3/4 of
/// the memory this process may use (the least of physical memory, the cgroup's memory.max and
/// RLIMIT_AS). Throws Input_error when DLAP_MEMORY_LIMIT is set to anything else ("abc", "0",
/// "-1", "inf").
std::size_t memory_limit_bytes();

/// Overrides the limit for this process (0 restores the default).
void set_memory_limit_bytes(std::size_t bytes);

/// The memory this process holds now: its resident set (bytes; 0 where /proc is absent).
std::size_t memory_in_use_bytes();

/// Throws Resource_error naming `what` when `bytes` more than memory_in_use_bytes() would
/// exceed memory_limit_bytes(): each stage of a run is checked with what the earlier ones still
/// hold, so the limit bounds the run's peak, not single allocations. `hint` is appended to the
/// message (for instance the step h that would fit).
void check_memory(double bytes, const std::string& what, const std::string& hint = "");

namespace internal {
// Peak memory of building a digital surface, per surfel (the Surface_mesh with its maps and the
// builder's buffers): 239-241 B measured (peak RSS less the start and the grid) on a sphere and
// a torus at h = 0.005, Goursat at 0.08 and a gyroid of 1.1e6 surfels; 160-200 B on small images.
constexpr double surface_bytes_per_surfel = 250.0;
}  // namespace internal

/// Returns the memory the allocator holds free to the system (glibc's malloc_trim), so that
/// memory_in_use_bytes() after a large computation counts what is still used, not what the
/// allocator kept: called between the slabs of a run. A no-op elsewhere.
void release_free_memory();

/// "1.5 GiB" style formatting for messages.
std::string format_bytes(double bytes);

}  // namespace dlap

#endif
