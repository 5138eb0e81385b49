// File access that hostile paths cannot hang or corrupt: reading opens only regular files
// (never a FIFO, device or directory, which can block or never end) up to a size limit;
// writing goes to a temporary file in the target's folder that replaces the target only after
// every byte was written and synced, so a failed write leaves no partial file.
// Used by the scene loader, core/image and the stats writer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace restir {

// Reads the whole of `path` when it is a regular file of at most `maxBytes` bytes. Returns false
// with `error` set to a short lower-case reason ("No such file or directory", "is a FIFO, not a
// regular file", "is 5368709120 bytes, more than the limit of 2147483648") otherwise. Never
// blocks on a FIFO and never reads a device.
bool readRegularFile(const std::string& path, uint64_t maxBytes, std::vector<unsigned char>& bytes,
                     std::string& error);

// Writes `size` bytes to `path`, creating missing parent folders. A regular (or new) file is
// written as ".<name>.tmp-<pid>-<n>" beside it, fsync'ed, closed and renamed over the target;
// any failure removes the temporary file and leaves the target as it was. A character device
// (/dev/null, /dev/full) is written directly. Throws restir::Error("<path>: cannot write
// (<reason>)"), e.g. "No space left on device" or "File too large".
void writeFileAtomic(const std::string& path, const void* data, size_t size);

// Checks, before long work, that writeFileAtomic(path, ...) can succeed as far as the file
// system tells in advance: creates the parent folders and a probe file beside the target (or
// opens an existing character device for writing). Throws restir::Error("<path>: cannot write
// (<reason>)") or "<path>: cannot create directory <dir> (<reason>)".
void checkWritable(const std::string& path);

// Creates the parent folders of `path`; throws restir::Error("<path>: cannot create directory
// <dir> (<reason>)").
void createParentDirectories(const std::string& path);

}  // namespace restir
