// Input opening and output commits of the host (segue/files/files.hpp).
#include "segue/files/files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

namespace segue::files {
namespace fs = std::filesystem;
namespace {

// What a non-regular file is, for the messages.
const char *kind_of(mode_t mode) {
   if (S_ISDIR(mode))
      return "a directory";
   if (S_ISLNK(mode))
      return "a symbolic link";
   if (S_ISFIFO(mode))
      return "a FIFO";
   if (S_ISSOCK(mode))
      return "a socket";
   if (S_ISCHR(mode))
      return "a character device";
   if (S_ISBLK(mode))
      return "a block device";
   return "not a regular file";
}

[[noreturn]] void fail(const std::string &path, std::string_view what) {
   throw FileError(fmt::format("{}: {}", path, what));
}

[[noreturn]] void fail_errno(const std::string &path, std::string_view doing, int error) {
   fail(path, fmt::format("{}: {}", doing, std::strerror(error)));
}

// The registry of live temporaries: fixed slots, so that a signal handler can walk it without
// allocating. state 0 free, 1 being filled (not visible to the handler), 2 live.
struct Slot {
   std::atomic<int> state{0};
   bool             directory = false;
   char             path[PATH_MAX] = {};
};
std::array<Slot, 64> registry;
static_assert(std::atomic<int>::is_always_lock_free);

// A slot index, or -1 when the table is full or the path too long (the temporary is then only
// removed by the normal error paths, not by a signal handler).
int register_temporary(const std::string &path, bool directory) noexcept {
   if (path.size() >= PATH_MAX)
      return -1;
   for (std::size_t i = 0; i < registry.size(); ++i) {
      int free = 0;
      if (!registry[i].state.compare_exchange_strong(free, 1))
         continue;
      std::memcpy(registry[i].path, path.c_str(), path.size() + 1);
      registry[i].directory = directory;
      registry[i].state.store(2, std::memory_order_release);
      return int(i);
   }
   return -1;
}

void unregister_temporary(int slot) noexcept {
   if (slot >= 0)
      registry[std::size_t(slot)].state.store(0, std::memory_order_release);
}

std::string random_suffix() {
   static constexpr char letters[] =
       "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
   std::array<unsigned char, 6> bytes{};
   std::size_t                  got = 0;
   while (got < bytes.size()) {
      const ssize_t n = ::getrandom(bytes.data() + got, bytes.size() - got, 0);
      if (n < 0 && errno != EINTR)
         throw FileError(fmt::format("getrandom: {}", std::strerror(errno)));
      got += n > 0 ? std::size_t(n) : 0;
   }
   std::string out;
   for (const unsigned char b : bytes)
      out += letters[b % (sizeof letters - 1)];
   return out;
}

std::string without_trailing_slashes(std::string path) {
   while (path.size() > 1 && path.back() == '/')
      path.pop_back();
   return path;
}

std::string parent_of(const std::string &path) {
   const fs::path parent = fs::path(path).parent_path();
   return parent.empty() ? std::string(".") : parent.string();
}

void write_all(int fd, std::string_view contents, const std::string &path) {
   std::size_t written = 0;
   while (written < contents.size()) {
      const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
      if (n < 0) {
         if (errno == EINTR)
            continue;
         fail_errno(path, "cannot write", errno);
      }
      written += std::size_t(n);
   }
   if (::fsync(fd) != 0)
      fail_errno(path, "cannot write", errno);
}

// Creates "<path>.tmp-XXXXXX" exclusively (never through a planted file or symlink); its name.
int create_temporary(const std::string &path, std::string &temporary) {
   for (int attempt = 0; attempt < 100; ++attempt) {
      temporary = fmt::format("{}.tmp-{}", path, random_suffix());
      const int fd =
          ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
      if (fd >= 0 || errno != EEXIST)
         return fd;
   }
   errno = EEXIST;
   return -1;
}

// Makes the data of a rename durable: the folder's entry, not only the file's blocks.
void sync_folder(const std::string &folder) noexcept {
   const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
   if (fd >= 0) {
      ::fsync(fd);
      ::close(fd);
   }
}

} // namespace

// `path` must be absent or a regular file to be replaced.
void check_output_file(const std::string &path) {
   struct stat st {};
   if (::lstat(path.c_str(), &st) != 0) {
      if (errno == ENOENT)
         return;
      fail_errno(path, "cannot write", errno);
   }
   if (!S_ISREG(st.st_mode))
      fail(path,
           fmt::format("is {}, not a regular file: refusing to replace it", kind_of(st.st_mode)));
}

// An existing output folder may be replaced only when it holds files of the same kind of output.
void check_output_folder(const std::string &path, const std::vector<std::string> &names) {
   const std::string dir = without_trailing_slashes(path); // "link/" would follow the link
   struct stat       st {};
   if (::lstat(dir.c_str(), &st) != 0) {
      if (errno == ENOENT)
         return;
      fail_errno(dir, "cannot write", errno);
   }
   if (!S_ISDIR(st.st_mode))
      fail(dir, fmt::format("is {}, not a folder: refusing to replace it", kind_of(st.st_mode)));
   std::error_code ec;
   for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      const auto        status = it->symlink_status(ec);
      // A name with one '*' stands for the names with its prefix and suffix ("frame_*.png").
      const auto matches = [&](const std::string &pattern) {
         const auto star = pattern.find('*');
         if (star == std::string::npos)
            return pattern == name;
         const std::string_view prefix(pattern.data(), star), suffix(pattern.data() + star + 1);
         return name.size() >= prefix.size() + suffix.size() && name.starts_with(prefix) &&
                name.ends_with(suffix);
      };
      if (std::none_of(names.begin(), names.end(), matches) || !fs::is_regular_file(status))
         fail(dir, fmt::format("holds '{}', which this command does not write: refusing to replace "
                               "the folder (choose a new or empty folder)",
                               name));
   }
   if (ec)
      fail(dir, fmt::format("cannot read the folder: {}", ec.message()));
}

namespace {

// An flock held while the object lives.
class Lock {
 public:
   explicit Lock(const std::string &path) {
      fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
      if (fd_ < 0)
         fail_errno(path, "cannot open the lock file", errno);
      struct stat st {};
      if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
         ::close(fd_);
         fail(path, "the lock file is not a regular file");
      }
      while (::flock(fd_, LOCK_EX) != 0)
         if (errno != EINTR) {
            const int error = errno;
            ::close(fd_);
            fail_errno(path, "cannot lock", error);
         }
   }
   ~Lock() { ::close(fd_); }
   Lock(const Lock &) = delete;
   Lock &operator=(const Lock &) = delete;

 private:
   int fd_ = -1;
};

// Temporaries left by a process that was killed (SIGKILL, a power cut) are removed by the next
// write of the same output: "<name>.tmp-XXXXXX" (and "<name>.old-XXXXXX") beside it, owned by this
// user, not locked (a live writer holds an flock on its temporary for its lifetime) and older
// than a minute (a writer that has created its temporary but not yet locked it is not swept).
void remove_stale_temporaries(const std::string &path, bool folders) noexcept {
   const fs::path    target(path);
   const fs::path    parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
   const std::string name = target.filename().string();
   std::error_code   ec;
   for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string entry = it->path().filename().string();
      const bool        ours = entry.size() == name.size() + 11 && entry.starts_with(name) &&
                        (entry.compare(name.size(), 5, ".tmp-") == 0 ||
                         (folders && entry.compare(name.size(), 5, ".old-") == 0));
      struct stat st {};
      if (!ours || ::lstat(it->path().c_str(), &st) != 0 || st.st_uid != ::geteuid() ||
          (folders ? !S_ISDIR(st.st_mode) : !S_ISREG(st.st_mode)) ||
          st.st_mtime > ::time(nullptr) - 60)
         continue;
      const int fd = ::open(it->path().c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
      if (fd < 0)
         continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) { // no live owner
         std::error_code ignored;
         fs::remove_all(it->path(), ignored);
      }
      ::close(fd);
   }
}

} // namespace

namespace {

// An input is a regular file within max_input_bytes.
void check_input_stat(const std::string &path, const struct stat &st, std::string_view expected) {
   if (S_ISDIR(st.st_mode))
      fail(path, fmt::format("is a directory, expected {}", expected));
   if (!S_ISREG(st.st_mode))
      fail(path,
           fmt::format("is {}, not a regular file (expected {})", kind_of(st.st_mode), expected));
   if (std::uint64_t(st.st_size) > max_input_bytes)
      fail(path, fmt::format("{} bytes, more than the input limit of {} bytes", st.st_size,
                             max_input_bytes));
}

} // namespace

void check_input(const std::string &path, std::string_view expected) {
   struct stat st {};
   if (::stat(path.c_str(), &st) == 0)
      check_input_stat(path, st, expected);
}

std::string read_input(const std::string &path, std::string_view expected) {
   const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
   if (fd < 0)
      fail(path, "cannot open the file");
   struct Closer {
      int fd;
      ~Closer() { ::close(fd); }
   } closer{fd};
   struct stat st {};
   if (::fstat(fd, &st) != 0)
      fail_errno(path, "cannot read the file", errno);
   check_input_stat(path, st, expected);
   std::string text(std::size_t(st.st_size), '\0');
   std::size_t got = 0;
   while (true) {
      if (got == text.size()) { // the file grew since fstat: read on, up to the limit
         if (text.size() >= max_input_bytes)
            fail(path, fmt::format("more than the input limit of {} bytes", max_input_bytes));
         text.resize(std::min<std::size_t>(max_input_bytes, text.size() + 65536));
      }
      const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
      if (n < 0) {
         if (errno == EINTR)
            continue;
         fail_errno(path, "cannot read the file", errno);
      }
      if (n == 0)
         break;
      got += std::size_t(n);
   }
   text.resize(got);
   return text;
}

void write_file_atomically(const std::string &path, std::string_view contents) {
   check_output_file(path);
   // Its folder is made if needed, as a run folder's parents are (OutputFolder).
   std::error_code ec;
   fs::create_directories(parent_of(fs::absolute(fs::path(path)).lexically_normal().string()), ec);
   if (ec)
      fail(path, fmt::format("cannot create its folder: {}", ec.message()));
   remove_stale_temporaries(path, false);
   std::string temporary;
   const int   fd = create_temporary(path, temporary);
   if (fd < 0)
      fail_errno(path, "cannot write", errno);
   ::flock(fd, LOCK_EX | LOCK_NB); // "in use" for remove_stale_temporaries, until closed
   const int slot = register_temporary(temporary, false);
   try {
      write_all(fd, contents, path);
   } catch (...) {
      ::close(fd);
      ::unlink(temporary.c_str());
      unregister_temporary(slot);
      throw;
   }
   const int closed = ::close(fd);
   const int close_error = errno;
   if (closed != 0 || std::rename(temporary.c_str(), path.c_str()) != 0) {
      const int error = closed != 0 ? close_error : errno;
      ::unlink(temporary.c_str());
      unregister_temporary(slot);
      fail_errno(path, "cannot write", error);
   }
   unregister_temporary(slot);
   sync_folder(parent_of(path));
}

OutputFolder::OutputFolder(std::string dir, std::vector<std::string> replaceable)
    : shown_(without_trailing_slashes(std::move(dir))),
      // Absolute: "-o ." is the current folder; its temporary and lock go beside it, not in it.
      dir_(without_trailing_slashes(fs::absolute(fs::path(shown_)).lexically_normal().string())),
      replaceable_(std::move(replaceable)) {
   check_output_folder(shown_, replaceable_);
   std::error_code ec;
   fs::create_directories(parent_of(dir_), ec);
   if (ec)
      fail(shown_, fmt::format("cannot create the output folder: {}", ec.message()));
   for (int attempt = 0; attempt < 100 && temporary_.empty(); ++attempt) {
      const std::string candidate = fmt::format("{}.tmp-{}", dir_, random_suffix());
      if (::mkdir(candidate.c_str(), 0777) == 0)
         temporary_ = candidate;
      else if (errno != EEXIST)
         fail(shown_, fmt::format("cannot create the output folder: {}", std::strerror(errno)));
   }
   if (temporary_.empty())
      fail(shown_, "cannot create the output folder: no free temporary name");
   temporary_slot_ = register_temporary(temporary_, true);
   temporary_fd_ = ::open(temporary_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
   if (temporary_fd_ >= 0)
      ::flock(temporary_fd_, LOCK_EX | LOCK_NB); // "in use" for remove_stale_temporaries
}

OutputFolder::~OutputFolder() {
   if (!committed_)
      discard();
}

void OutputFolder::discard() noexcept {
   for (std::size_t i = written_.size(); i-- > 0;) {
      ::unlink((temporary_ + "/" + written_[i]).c_str());
      unregister_temporary(file_slots_[i]);
   }
   written_.clear();
   file_slots_.clear();
   ::rmdir(temporary_.c_str());
   unregister_temporary(temporary_slot_);
   if (temporary_fd_ >= 0)
      ::close(temporary_fd_);
   temporary_fd_ = -1;
   temporary_slot_ = -1;
}

void OutputFolder::write(const std::string &name, std::string_view contents) {
   const std::string target = shown_ + "/" + name;
   const std::string path = temporary_ + "/" + name;
   const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
   if (fd < 0)
      fail_errno(target, "cannot write", errno);
   written_.push_back(name);
   file_slots_.push_back(register_temporary(path, false));
   try {
      write_all(fd, contents, target);
   } catch (...) {
      ::close(fd);
      throw; // the destructor removes the file and the folder
   }
   if (::close(fd) != 0)
      fail_errno(target, "cannot write", errno);
}

void OutputFolder::commit() {
   sync_folder(temporary_);
   const Lock lock(dir_ + ".lock");
   remove_stale_temporaries(dir_, true);    // under the lock: no other commit of dir_ is running
   check_output_folder(dir_, replaceable_); // again: the folder may have changed meanwhile
   std::string previous;                    // where the replaced folder went, to be removed
   struct stat st {};
   if (::lstat(dir_.c_str(), &st) != 0) {
      if (std::rename(temporary_.c_str(), dir_.c_str()) != 0)
         fail_errno(shown_, "cannot write", errno);
   } else if (::renameat2(AT_FDCWD, temporary_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) ==
              0) {
      previous = temporary_;
   } else if (errno == EINVAL || errno == ENOSYS) { // no RENAME_EXCHANGE on this file system
      previous = fmt::format("{}.old-{}", dir_, random_suffix());
      if (std::rename(dir_.c_str(), previous.c_str()) != 0)
         fail_errno(shown_, "cannot write", errno);
      if (std::rename(temporary_.c_str(), dir_.c_str()) != 0) {
         const int error = errno;
         std::rename(previous.c_str(), dir_.c_str());
         fail_errno(shown_, "cannot write", error);
      }
   } else {
      fail_errno(shown_, "cannot write", errno);
   }
   committed_ = true;
   ::close(temporary_fd_);
   temporary_fd_ = -1;
   for (const int slot : file_slots_)
      unregister_temporary(slot);
   unregister_temporary(temporary_slot_);
   sync_folder(parent_of(dir_));
   if (!previous.empty()) { // a previous output, checked above to hold only our files
      std::error_code ec;
      fs::remove_all(previous, ec);
   }
}

void check_free_space(const std::string &target, std::uint64_t bytes) {
   fs::path        folder = fs::absolute(fs::path(target)).parent_path();
   std::error_code ec;
   while (!folder.empty() && !fs::is_directory(folder, ec) && folder != folder.parent_path())
      folder = folder.parent_path();
   struct statvfs sv {};
   if (::statvfs(folder.c_str(), &sv) != 0)
      return; // no answer: the writes themselves will report a full disk
   const std::uint64_t available = std::uint64_t(sv.f_bavail) * std::uint64_t(sv.f_frsize);
   if (available < bytes)
      fail(target,
           fmt::format("not enough free space: {} bytes needed, {} available", bytes, available));
}

void remove_live_temporaries() noexcept {
   for (const bool folders : {false, true}) // the files first, then their (then empty) folders
      for (auto &slot : registry)
         if (slot.state.load(std::memory_order_acquire) == 2 && slot.directory == folders) {
            if (folders)
               ::rmdir(slot.path);
            else
               ::unlink(slot.path);
         }
}

} // namespace segue::files
