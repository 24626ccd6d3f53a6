#include "io/staged_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace uavmpc::io {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw IoError("cannot write '" + path + "': " + why);
}

/// Gives the O_TMPFILE file fd the name path: through /proc/self/fd (no privilege needed), else
/// AT_EMPTY_PATH (needs CAP_DAC_READ_SEARCH). A stale file of that name (a killed process with our
/// pid) is replaced. False with errno set.
bool LinkUnnamed(int fd, const std::string& path) {
  const std::string proc = "/proc/self/fd/" + std::to_string(fd);
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, path.c_str(), AT_SYMLINK_FOLLOW) == 0) return true;
    if (errno == ENOENT && ::linkat(fd, "", AT_FDCWD, path.c_str(), AT_EMPTY_PATH) == 0) return true;
    if (errno != EEXIST || ::unlink(path.c_str()) != 0) return false;
  }
  return false;
}

std::FILE* AnonymousTemporary(const std::string& path) {
  std::FILE* f = std::tmpfile();
  if (f == nullptr) Fail(path, std::string("no temporary file for staging: ") + std::strerror(errno));
  return f;
}

}  // namespace

StagedFile::StagedFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) Fail(path_, "the path is empty");
  if (path_ == "-") {
    kind_ = Kind::kStdout;
    file_ = AnonymousTemporary(path_);
    return;
  }
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) Fail(path_, "it is a directory");
    if (::access(path_.c_str(), W_OK) != 0) Fail(path_, std::string("not writable: ") + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) {  // a device, FIFO or socket: written in place at Commit
      kind_ = Kind::kSpecial;
      file_ = AnonymousTemporary(path_);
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
  tmp_ = target_ + ".tmp-" + std::to_string(::getpid());
  // An unnamed file in the target's directory (O_TMPFILE): it has no name until Commit links it,
  // so a process killed while writing (kill -9) leaves nothing behind. Filesystems without
  // O_TMPFILE (EOPNOTSUPP, EISDIR on old kernels) get the named temporary.
  const std::filesystem::path parent = std::filesystem::path(target_).parent_path();
  int fd = ::open(parent.empty() ? "." : parent.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
  unnamed_ = fd >= 0;
  if (!unnamed_) {
    fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno == EEXIST) {  // left by a killed process that had our pid
      ::unlink(tmp_.c_str());
      fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    }
  }
  if (fd < 0) Fail(path_, std::strerror(errno));
  if (mode_ != 0) {
    (void)::fchmod(fd, static_cast<mode_t>(mode_));  // keep the replaced file's mode
  } else if (unnamed_) {  // open's mode of an O_TMPFILE is not reduced by the umask on every kernel
    const mode_t mask = ::umask(0);
    ::umask(mask);
    (void)::fchmod(fd, static_cast<mode_t>(0666 & ~mask));
  }
  file_ = ::fdopen(fd, "wb");
  if (file_ == nullptr) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    if (!unnamed_) ::unlink(tmp_.c_str());
    Fail(path_, why);
  }
}

StagedFile::~StagedFile() {
  if (file_ == nullptr) return;
  std::fclose(file_);  // an unnamed temporary disappears with its descriptor
  if (kind_ == Kind::kRegular && !unnamed_) ::unlink(tmp_.c_str());
}

void StagedFile::Write(const char* data, std::size_t size) {
  if (file_ == nullptr) throw IoError("'" + path_ + "' is already committed");
  if (size > 0 && std::fwrite(data, 1, size, file_) != size) Fail(path_, std::strerror(errno));
}

void StagedFile::CopyStagedTo(int fd) {
  std::rewind(file_);
  char buffer[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file_)) > 0) {
    const char* p = buffer;
    while (n > 0) {
      const ssize_t w = ::write(fd, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) Fail(path_, std::strerror(errno));
      p += w;
      n -= static_cast<std::size_t>(w);
    }
  }
  if (std::ferror(file_)) Fail(path_, "cannot read back the staged content");
}

void StagedFile::Commit() {
  if (file_ == nullptr) throw IoError("'" + path_ + "' is already committed");
  if (std::fflush(file_) != 0 || std::ferror(file_)) Fail(path_, std::strerror(errno));
  if (kind_ == Kind::kRegular) {
    // The unnamed file gets the temporary name, then the rename publishes it: a kill between
    // the two system calls is the only one that can leave `<target>.tmp-<pid>` behind.
    if (unnamed_ && !LinkUnnamed(::fileno(file_), tmp_)) {
      const std::string why = std::strerror(errno);
      std::fclose(file_);
      file_ = nullptr;
      Fail(path_, "cannot name the staged file: " + why);
    }
    const bool closed = std::fclose(file_) == 0;
    const std::string why = std::strerror(errno);
    file_ = nullptr;
    if (!closed || std::rename(tmp_.c_str(), target_.c_str()) != 0) {
      const std::string reason = closed ? std::strerror(errno) : why;
      ::unlink(tmp_.c_str());
      Fail(path_, reason);
    }
    return;
  }
  // Special file or stdout: the staged bytes are copied in; the anonymous temporary goes on fclose.
  struct Closer {
    std::FILE*& f;
    ~Closer() {
      std::fclose(f);
      f = nullptr;
    }
  } closer{file_};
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
