#include "io/staged_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace uavmpc::io {
namespace {

constexpr std::size_t kBufferBytes = std::size_t{1} << 16;

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw IoError("cannot write '" + path + "': " + why);
}

/// Links the O_TMPFILE file fd under path: through /proc/self/fd (no privilege needed), else
/// AT_EMPTY_PATH (needs CAP_DAC_READ_SEARCH). False with errno set (EEXIST: path exists).
bool LinkUnnamed(int fd, const std::string& path) {
  const std::string proc = "/proc/self/fd/" + std::to_string(fd);
  if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, path.c_str(), AT_SYMLINK_FOLLOW) == 0) return true;
  return errno == ENOENT && ::linkat(fd, "", AT_FDCWD, path.c_str(), AT_EMPTY_PATH) == 0;
}

/// LinkUnnamed onto a temporary name of ours: a stale file of that name (a killed process that had
/// our pid) is replaced.
bool LinkUnnamedReplacing(int fd, const std::string& path) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (LinkUnnamed(fd, path)) return true;
    if (errno != EEXIST || ::unlink(path.c_str()) != 0) return false;
  }
  return false;
}

/// The process's file-mode creation mask, read once. /proc/self/status has it without changing it;
/// the fallback (umask(0) then back) is safe only while one thread runs, which holds at the first
/// StagedFile of every command (a sweep writes sweep.json before its threads start). Setting the
/// mask at every file, as before, raced with the other threads' files and directories: a sweep
/// with -j 2 made some of them world-writable.
mode_t ProcessUmask() {
  static const mode_t mask = [] {
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("Umask:", 0) == 0) return static_cast<mode_t>(std::strtoul(line.c_str() + 6, nullptr, 8));
    const mode_t m = ::umask(0);
    ::umask(m);
    return m;
  }();
  return mask;
}

/// An anonymous read-write temporary (staging for a special file or standard output): an
/// O_TMPFILE in the temporary directory, else a named one unlinked at once.
int AnonymousTemporary(const std::string& path) {
  const char* env = std::getenv("TMPDIR");
  const std::string dir = env != nullptr && *env != '\0' ? env : "/tmp";
  int fd = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd < 0) {
    std::string name = dir + "/uavmpc-staged-XXXXXX";
    fd = ::mkostemp(name.data(), O_CLOEXEC);
    if (fd >= 0) ::unlink(name.c_str());
  }
  if (fd < 0) Fail(path, std::string("no temporary file for staging: ") + std::strerror(errno));
  return fd;
}

/// Writes all of data to fd. False with errno set.
bool WriteAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t w = ::write(fd, data, size);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      if (w == 0) errno = EIO;
      return false;
    }
    data += w;
    size -= static_cast<std::size_t>(w);
  }
  return true;
}

}  // namespace

StagedFile::StagedFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) Fail(path_, "the path is empty");
  if (path_ == "-") {
    kind_ = Kind::kStdout;
    fd_ = AnonymousTemporary(path_);
    return;
  }
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) Fail(path_, "it is a directory");
    if (::access(path_.c_str(), W_OK) != 0) Fail(path_, std::string("not writable: ") + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) {  // a device, FIFO or socket: written in place at Commit
      kind_ = Kind::kSpecial;
      fd_ = AnonymousTemporary(path_);
      return;
    }
    mode_ = static_cast<unsigned>(st.st_mode & 07777);
    char* real = ::realpath(path_.c_str(), nullptr);  // replace the file a symbolic link points to
    target_ = real != nullptr ? real : path_;
    std::free(real);
  } else if (errno == ENOENT) {
    target_ = path_;
  } else {
    Fail(path_, std::strerror(errno));  // e.g. a path component that is not a directory
  }
  // An unnamed file in the target's directory (O_TMPFILE): it has no name until Commit links it,
  // so a process killed while writing (kill -9) leaves nothing behind. Filesystems without
  // O_TMPFILE (EOPNOTSUPP, EISDIR on old kernels) get the named temporary.
  const std::filesystem::path parent = std::filesystem::path(target_).parent_path();
  int fd = ::open(parent.empty() ? "." : parent.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
  unnamed_ = fd >= 0;
  if (!unnamed_) {
    const std::string tmp = TmpName();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno == EEXIST) {  // left by a killed process that had our pid
      ::unlink(tmp.c_str());
      fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    }
    named_tmp_ = fd >= 0;
  }
  if (fd < 0) Fail(path_, std::strerror(errno));
  if (mode_ != 0) {
    (void)::fchmod(fd, static_cast<mode_t>(mode_));  // keep the replaced file's mode
  } else if (unnamed_) {  // open's mode of an O_TMPFILE is not reduced by the umask on every kernel
    (void)::fchmod(fd, static_cast<mode_t>(0666 & ~ProcessUmask()));
  }
  fd_ = fd;
}

StagedFile::~StagedFile() {
  if (fd_ < 0) return;
  Close();  // an unnamed temporary disappears with its descriptor
  if (named_tmp_) ::unlink(TmpName().c_str());
}

std::string StagedFile::TmpName() const { return target_ + ".tmp-" + std::to_string(::getpid()); }

void StagedFile::Close() {
  ::close(fd_);
  fd_ = -1;
}

void StagedFile::Flush() {
  if (!buffer_.empty() && !WriteAll(fd_, buffer_.data(), buffer_.size())) Fail(path_, std::strerror(errno));
  buffer_.clear();
}

void StagedFile::Write(const char* data, std::size_t size) {
  if (fd_ < 0) throw IoError("'" + path_ + "' is already committed");
  if (buffer_.size() + size > kBufferBytes) {
    Flush();
    if (size >= kBufferBytes) {  // a large piece goes straight through
      if (!WriteAll(fd_, data, size)) Fail(path_, std::strerror(errno));
      return;
    }
  }
  if (buffer_.capacity() < kBufferBytes) buffer_.reserve(kBufferBytes);  // once: no allocation per row after
  buffer_.append(data, size);
}

void StagedFile::CopyStagedTo(int fd) {
  if (::lseek(fd_, 0, SEEK_SET) != 0)
    Fail(path_, std::string("cannot read back the staged content: ") + std::strerror(errno));
  std::string chunk(kBufferBytes, '\0');
  for (;;) {
    const ssize_t n = ::read(fd_, chunk.data(), chunk.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) Fail(path_, std::string("cannot read back the staged content: ") + std::strerror(errno));
    if (n == 0) return;
    if (!WriteAll(fd, chunk.data(), static_cast<std::size_t>(n))) Fail(path_, std::strerror(errno));
  }
}

void StagedFile::Commit() {
  if (fd_ < 0) throw IoError("'" + path_ + "' is already committed");
  try {
    Flush();
  } catch (...) {
    Close();
    if (named_tmp_) ::unlink(TmpName().c_str());
    throw;
  }
  if (kind_ == Kind::kRegular) {
    // A target that did not exist: the unnamed file is linked under its name, whole (EEXIST if
    // one appeared meanwhile: then as for an existing target). An existing target: the unnamed
    // file gets the temporary name, then the rename publishes it; a kill between those two
    // system calls is the only one that can leave `<target>.tmp-<pid>` behind.
    if (unnamed_ && mode_ == 0 && LinkUnnamed(fd_, target_)) {
      const bool closed = ::close(fd_) == 0 || errno == EINTR;
      const std::string why = std::strerror(errno);
      fd_ = -1;
      if (!closed) Fail(path_, why);
      return;
    }
    const std::string tmp = TmpName();
    if (unnamed_ && !LinkUnnamedReplacing(fd_, tmp)) {
      const std::string why = std::strerror(errno);
      Close();
      Fail(path_, "cannot name the staged file: " + why);
    }
    const bool closed = ::close(fd_) == 0 || errno == EINTR;
    const std::string why = std::strerror(errno);
    fd_ = -1;
    named_tmp_ = false;
    if (!closed || std::rename(tmp.c_str(), target_.c_str()) != 0) {
      const std::string reason = closed ? std::strerror(errno) : why;
      ::unlink(tmp.c_str());
      Fail(path_, reason);
    }
    return;
  }
  // Special file or stdout: the staged bytes are copied in; the anonymous temporary goes on close.
  struct Closer {
    StagedFile& f;
    ~Closer() { f.Close(); }
  } closer{*this};
  if (kind_ == Kind::kStdout) {
    std::fflush(stdout);
    CopyStagedTo(STDOUT_FILENO);
    return;
  }
  const int fd = ::open(path_.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);  // never O_CREAT: in place only
  if (fd < 0) Fail(path_, std::strerror(errno));
  try {
    CopyStagedTo(fd);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0 && errno != EINTR) Fail(path_, std::strerror(errno));
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot read: " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError(path + ": cannot read: " + std::strerror(errno));
  return ss.str();
}

std::string SidecarPath(const std::string& trace_path, const std::string& suffix) {
  std::filesystem::path p(trace_path);
  std::string ext = p.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".csv") p.replace_extension();
  return p.string() + suffix;
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  StagedFile file(path);
  file.Write(content);
  file.Commit();
}

bool SameFile(const std::string& a, const std::string& b) {
  struct stat sa {
  }, sb{};
  const bool ea = ::stat(a.c_str(), &sa) == 0, eb = ::stat(b.c_str(), &sb) == 0;
  if (ea && eb) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (ea != eb) return false;
  std::error_code ca, cb;
  const auto pa = std::filesystem::weakly_canonical(std::filesystem::absolute(a, ca), ca);
  const auto pb = std::filesystem::weakly_canonical(std::filesystem::absolute(b, cb), cb);
  return !ca && !cb && pa == pb;
}

void CheckOutputs(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
  auto is_char_device = [](const std::string& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
  };
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const std::string& out = outputs[k];
    if (out.empty()) continue;
    if (out != "-")
      for (const auto& in : inputs)
        if (!in.empty() && in != "-" && SameFile(out, in))
          throw OutputConflict("the output '" + out + "' is the input file '" + in +
                               "': refusing to overwrite it (choose another output path)");
    for (std::size_t j = 0; j < k; ++j) {
      const std::string& other = outputs[j];
      if (other.empty()) continue;
      const bool both_stdout = out == "-" && other == "-";
      // Two outputs into one device (e.g. /dev/null) are harmless; into one file, one would be lost.
      if (both_stdout || (out != "-" && other != "-" && !is_char_device(out) && SameFile(out, other)))
        throw OutputConflict(both_stdout ? std::string("two outputs are '-' (standard output): they would interleave; "
                                                       "write one of them to a file")
                                         : "the outputs '" + other + "' and '" + out +
                                               "' are the same file: one would overwrite the other");
    }
  }
}

}  // namespace uavmpc::io
