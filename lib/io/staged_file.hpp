#pragma once
/// Output files that appear whole or not at all, and never destroy what they must not.
///
/// A command opens every output first (StagedFile: an unwritable path fails before any work),
/// writes them, then commits them together; an error in between leaves nothing under a final
/// name. Three kinds of target:
///   * a regular file, or a path that does not exist yet: written to an unnamed file in the
///     target's directory (O_TMPFILE). Commit links it under the target's name when there is no
///     such file (linkat(2) fails rather than replace one: the name appears with the whole
///     content), else names it `<target>.tmp-<pid>` and renames that onto the target (rename(2)
///     is atomic); a process killed before Commit leaves nothing. Where the filesystem has no
///     O_TMPFILE the named temporary is written from the start. A symbolic link is followed, so
///     the file it points to is replaced and the link kept; an existing file keeps its
///     permission bits, a new one gets 0666 less the process's umask (read once per process).
///     The content is buffered here (64 kB) and written with write(2): no stdio stream, whose
///     set-up costs two system calls a file (a sweep point writes four files).
///   * an existing special file (a device such as /dev/null, a FIFO, a socket): staged in an
///     anonymous temporary file and copied into the special file, opened in place, at Commit.
///     Renaming onto it would replace the device node with a regular file.
///   * "-": standard output, staged the same way.
/// A directory, or an existing file without write permission, is an IoError at construction.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace uavmpc::io {

class StagedFile {
 public:
  /// Throws IoError naming path.
  explicit StagedFile(std::string path);
  ~StagedFile();
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  void Write(const char* data, std::size_t size);
  void Write(const std::string& text) { Write(text.data(), text.size()); }
  /// Flushes and publishes the content (rename, or copy into the special file / stdout), once.
  void Commit();
  const std::string& path() const { return path_; }

 private:
  enum class Kind { kRegular, kSpecial, kStdout };
  void Flush();  ///< writes the buffer to fd_
  void CopyStagedTo(int fd);
  std::string TmpName() const;  ///< `<target>.tmp-<pid>`
  void Close();                 ///< closes fd_ (and forgets it)
  std::string path_;            ///< as given (messages)
  std::string target_;          ///< the file renamed onto (symbolic links resolved)
  bool unnamed_ = false;        ///< kRegular: the file is an O_TMPFILE, named only at Commit
  bool named_tmp_ = false;      ///< kRegular: a `<target>.tmp-<pid>` exists (removed unless committed)
  Kind kind_ = Kind::kRegular;
  unsigned mode_ = 0;   ///< the permission bits of an existing target (0: a new file)
  int fd_ = -1;         ///< the staging file (-1: committed)
  std::string buffer_;  ///< content not yet written to fd_
};

/// Writes content to path through a StagedFile, committed at once. Throws IoError.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// The whole content of a file. Throws IoError ("PATH: cannot read: <reason>").
std::string ReadTextFile(const std::string& path);

/// The sidecar of a trace file: TRACE.csv → TRACE<suffix> (any other name: NAME<suffix>), e.g.
/// suffix ".meta.json" (io/trace_meta.hpp) or ".geometry.json" (io/geometry.hpp).
std::string SidecarPath(const std::string& trace_path, const std::string& suffix);

/// An output that would overwrite one of the command's inputs, or two outputs that are one file.
class OutputConflict : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// True when a and b name the same file: the same device and inode when both exist (so through
/// symbolic and hard links), else the same absolute path with links of the existing part resolved.
bool SameFile(const std::string& a, const std::string& b);

/// Throws OutputConflict when an output (empty entries ignored) is one of the inputs, or two
/// outputs are the same file ("-", standard output, at most once).
void CheckOutputs(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs);

}  // namespace uavmpc::io
