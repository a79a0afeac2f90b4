// Entry point of the fuzz targets (defined in fuzz_entry.cpp from fuzz_targets.h).
#ifndef DLAP_FUZZ_ENTRY_H
#define DLAP_FUZZ_ENTRY_H

#include <cstddef>
#include <cstdint>

/// Runs the target named `target` ("vol", "longvol", "raw", "off", "ply", "obj", "formula", "nii", "nrrd", "mha", "tif") on
/// one input; false for an unknown name.
bool dlap_fuzz_run(const char* target, const std::uint8_t* data, std::size_t size);

#endif
