// Durable writes (include/terra/runtime/durable.hpp).
#include "terra/runtime/durable.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "terra/core/error.hpp"

namespace terra::runtime {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& path, const char* what, int e) {
  raise(errc::io, fmt::format("{}: {}: {}", path, what, std::strerror(e)));
}

// The directory that holds `path` ("." for a bare name).
auto directory_of(const std::string& path) -> std::string {
  const fs::path dir = fs::path(path).parent_path();
  return dir.empty() ? std::string(".") : dir.string();
}

// fsync(2) of the directory, so that a rename in it is on disk too.
void sync_directory(const std::string& path) {
  const std::string dir = directory_of(path);
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) fail(path, "cannot open its directory to sync it", errno);
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    fail(path, "cannot sync its directory", e);
  }
  ::close(fd);
}

// rename(2) of `tmp` over `path`, then the directory's fsync; `tmp` removed on failure.
void rename_over(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    fail(path, "cannot rename the temporary over it", e);
  }
  sync_directory(path);
}

}  // namespace

auto temporary_for(const std::string& path) -> std::string {
  const fs::path target(path);
  return (target.parent_path() / fmt::format(".{}.tmp{}", target.filename().string(), ::getpid())).string();
}

void remove_stale_temporaries(const std::string& dir, const std::string& name) {
  const std::string prefix = name.empty() ? std::string(".") : fmt::format(".{}.tmp", name);
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir.empty() ? std::string(".") : dir, ec)) {
    const std::string f = e.path().filename().string();
    if (f.size() > prefix.size() && f.rfind(prefix, 0) == 0 && f.find(".tmp") != std::string::npos) fs::remove(e.path(), ec);
  }
}

void write_durably(const std::string& path, const std::string& content) {
  const std::string tmp = temporary_for(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, "cannot write", errno);
  auto give_up = [&](const char* what, int e) {
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, what, e);
  };
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t w = ::write(fd, content.data() + done, content.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) give_up("cannot write", w < 0 ? errno : EIO);
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) give_up("cannot sync", errno);
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    fail(path, "cannot write", e);
  }
  rename_over(tmp, path);
}

void commit_durably(const std::string& tmp, const std::string& path) {
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(path, "cannot open its temporary to sync it", errno);
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, "cannot sync", e);
  }
  ::close(fd);
  rename_over(tmp, path);
}

auto read_text(const std::string& path) -> std::string {
  std::ifstream f(path, std::ios::binary);
  if (!f) raise(errc::io, fmt::format("{}: cannot read ({})", path, std::strerror(errno)));
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) raise(errc::io, fmt::format("{}: cannot read", path));
  return ss.str();
}

}  // namespace terra::runtime
