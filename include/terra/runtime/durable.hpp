// terra::runtime durable writes: a file that is replaced whole or not at all, and that stays
// written once the call returns (a power cut or a killed process leaves the old file or the new one).
#pragma once

#include <string>

namespace terra::runtime {

/// The temporary a durable write of `path` goes through: ".NAME.tmpPID" in the same directory
/// (the same file system, so rename(2) is atomic; hidden, and one per process). A process killed
/// mid-write leaves it behind: a reader of `path` never sees it.
auto temporary_for(const std::string& path) -> std::string;

/// Remove what processes killed mid-write left in `dir`: the temporaries of `name` (".NAME.tmp*"),
/// or with `name` empty every hidden ".*.tmp*" entry. Call it before a run that writes there
/// starts (not while another process may be writing in `dir`). Errors are ignored.
void remove_stale_temporaries(const std::string& dir, const std::string& name = {});

/// Replace `path` by `content`: write(2) the whole content to temporary_for(path), fsync(2) it,
/// rename(2) it over `path`, then fsync(2) the directory. Guarantees: a reader sees the old file
/// or the new one, never a part; once the call returns the new file and its name are on disk.
/// On failure the temporary is removed, `path` is left as it was, and terra::error(io) names the
/// file and the system's reason (strerror).
void write_durably(const std::string& path, const std::string& content);

/// For a writer that streams into a temporary itself (closed, or at least flushed): fsync(2)
/// `tmp`, rename(2) it over `path`, then fsync(2) the directory. `tmp` must lie in the directory
/// of `path`. Guarantees as write_durably's; on failure `tmp` is removed and terra::error(io)
/// names the file and the system's reason.
void commit_durably(const std::string& tmp, const std::string& path);

/// The whole of a file's bytes. terra::error(io) "PATH: cannot read (reason)" when it cannot be.
auto read_text(const std::string& path) -> std::string;

}  // namespace terra::runtime
