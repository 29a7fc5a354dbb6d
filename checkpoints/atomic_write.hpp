// The one atomic write of the project: every file thermodem writes (checkpoints,
// sample files, HDF5 tables, the run folder's JSON and CSV files, a sweep's inputs) reaches its
// name through here, so that no reader ever sees a half-written file under a good file's name.
// The data go to a temporary file in the target's folder (target + ".tmp-<pid>": the name the
// run folders' clean-up recognises as a dead run's leftover), are flushed to the disk (fsync,
// its result checked), renamed over the target (atomic on POSIX within a folder), and the folder
// is flushed so that the rename itself survives a power cut (fsync of the folder, checked;
// a file system that cannot sync a folder, EINVAL, is accepted).
//
// It is its own library, dem_atomic_write, in the lowest layer that writes files: libdem (the
// engine) writes none; the checkpoint and sample-file writers here, every tool above (the CLI,
// the setup, the sweep) and the FMU importer (`thermodem cosim`) link it.
#pragma once

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

namespace dem {

// The message names the target, the step that failed and the system's reason:
// "<target>: cannot write: fsync of <tmp> failed: No space left on device".
struct AtomicWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The temporary name for `target`: target + ".tmp-<pid>".
std::filesystem::path temporary_path(const std::filesystem::path& target);

// Makes the complete file `tmp` (closed) the file `target`: fsync of tmp, rename, fsync of the
// folder. On failure AtomicWriteError is thrown, the target untouched up to the rename, and tmp
// removed unless `keep_on_failure` (a run's growing .partial file, which checkpoints refer to).
void commit_temporary(const std::filesystem::path& tmp, const std::filesystem::path& target,
                      bool keep_on_failure = false);

// `fill(tmp)` writes the whole file at tmp (and closes it); then commit_temporary(tmp, target).
// An exception from fill removes tmp and propagates unchanged.
void write_atomically(const std::filesystem::path& target, const std::function<void(const std::filesystem::path& tmp)>& fill);

// The same with the file's bytes given.
void write_atomically(const std::filesystem::path& target, const std::string& bytes);

}  // namespace dem
