// The host's file access, in one place (docs/outputs.md, docs/robustness.md): inputs opened so that
// a FIFO, a device or a huge file cannot hang or exhaust the host, and outputs committed so that a
// planted symlink, a device node at `-o`, two concurrent writers, a signal or a full disk never
// destroy a file nor leave half an output.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace segue::files {

// A file that cannot be read or written as asked. One line: "<path>: <what>". The task layer turns
// it into task::InputError (exit 2).
struct FileError : std::runtime_error {
   using std::runtime_error::runtime_error;
};

// The largest input file the host reads (manifests, demonstrations, robot files, model files,
// variables, skill configs): 256 MiB.
inline constexpr std::uint64_t max_input_bytes = std::uint64_t(256) << 20;

// The contents of an input file. Opened with O_RDONLY|O_NONBLOCK|O_NOCTTY (a FIFO cannot block the
// open), then fstat: a directory, FIFO, socket or device is refused, and so is a file above
// max_input_bytes; at most max_input_bytes are ever read. `expected` names what the file should be
// ("a JSON file"). FileError: "<path>: cannot open the file", "<path>: is a directory, expected
// <expected>", "<path>: is a FIFO, not a regular file (expected <expected>)", "<path>: N bytes,
// more than the input limit of 268435456 bytes".
std::string read_input(const std::string &path, std::string_view expected);

// The same checks without reading, for a file another reader will open (a skill's "_file" config
// value, read by its plugin): FileError when `path` exists but is not a regular file within
// max_input_bytes; nothing when it does not exist (its reader says so).
void check_input(const std::string &path, std::string_view expected);

// Writes `contents` to `path` atomically: a fresh temporary "<path>.tmp-XXXXXX" in the same folder
// (random name, O_CREAT|O_EXCL|O_NOFOLLOW: a planted file or symlink is never written through),
// written, fsync'ed, then renamed over `path`. `path` must be absent or a regular file: a symlink,
// device node, FIFO, socket or folder there is refused (FileError), never replaced. On any failure
// (ENOSPC, EFBIG, EIO) the temporary is removed and `path` is untouched. A missing folder of
// `path` is created first, as OutputFolder creates a run folder's parents.
void write_file_atomically(const std::string &path, std::string_view contents);

// The checks write_file_atomically and OutputFolder make before writing, for a command to call
// before long work (training, a run), so that a bad `-o` is refused at once. FileError as above.
void check_output_file(const std::string &path);
void check_output_folder(const std::string &dir, const std::vector<std::string> &replaceable);

// A folder of output files (a run folder) committed as a whole. The files are written into a fresh
// temporary folder "<dir>.tmp-XXXXXX" beside `dir`; commit() takes the lock "<dir>.lock" (flock)
// and renames the temporary folder into place: onto an absent `dir` with rename(2), over an
// existing one with renameat2(RENAME_EXCHANGE) (where a file system lacks it: `dir` renamed aside,
// the new folder renamed in), after which the previous folder is removed. A reader sees the old
// folder or the new one, never a mix. An existing `dir` is replaced only if it is a folder holding
// nothing but files named in `replaceable` (a previous output of the same kind; a name with one '*'
// matches any text in its place: "frame_*.png"); anything else is refused. Not committed (an exception, a return): the destructor removes the temporary folder.
class OutputFolder {
 public:
   OutputFolder(std::string dir, std::vector<std::string> replaceable);
   ~OutputFolder();
   OutputFolder(const OutputFolder &) = delete;
   OutputFolder &operator=(const OutputFolder &) = delete;

   // Writes one file of the folder (fsync'ed). `name` is a plain file name.
   void write(const std::string &name, std::string_view contents);
   void commit();

 private:
   void discard() noexcept;

   std::string              shown_; // as given, for messages
   std::string              dir_;   // absolute, for the operations
   std::string              temporary_;
   std::vector<std::string> replaceable_, written_;
   int                      temporary_slot_ = -1;
   int                      temporary_fd_ = -1; // holds the flock that marks the temporary live
   std::vector<int>         file_slots_;
   bool                     committed_ = false;
};

// Refuses (FileError "<target>: not enough free space: N bytes needed, M available") when the file
// system that will hold `target` (its nearest existing ancestor folder) has fewer than `bytes`
// bytes available to this user (statvfs f_bavail). Call it before long work whose output is
// predicted.
void check_free_space(const std::string &target, std::uint64_t bytes);

// Removes every temporary file and folder that a write in progress has created and not yet
// committed or removed. Async-signal-safe (only unlink and rmdir over a fixed table): a program's
// SIGINT/SIGTERM handler calls it. The SDK installs no handler itself.
void remove_live_temporaries() noexcept;

} // namespace segue::files
