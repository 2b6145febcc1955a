// The result store (include/terra/runtime/store.hpp).
#include "terra/runtime/store.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"

namespace terra::runtime {

namespace fs = std::filesystem;

namespace {

auto header_lines(const StoreFormat& f) -> std::size_t {
  return static_cast<std::size_t>(std::count(f.header.begin(), f.header.end(), '\n'));
}

void check_header(const StoreFormat& f, const std::string& found, const std::string& path) {
  if (f.check_header) return f.check_header(found, path);
  if (found == f.header || found + "\n" == f.header) return;
  const std::string there = found.substr(0, found.find('\n'));
  const std::string here = f.header.substr(0, f.header.find('\n'));
  raise(errc::bad_input,
        fmt::format("{}: the store was made with other settings (its header is '{}', not '{}'): use another directory, "
                    "or delete it to start afresh",
                    path, shown(there), shown(here)));
}

// The record of `line`'s key, or throws "PATH:LINE: why".
auto read_line(const StoreFormat& f, const std::string& line, const StoreLine& at) -> std::string {
  std::string key;
  if (!f.read) return line;
  if (const std::string why = f.read(line, at, key); !why.empty())
    raise(errc::bad_input, fmt::format("{}:{}: {}", at.path, at.line, why));
  return key;
}

}  // namespace

auto shown(const std::string& line, std::size_t n) -> std::string {
  std::string s = line.substr(0, n);
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  return s;
}

auto StoreText::kept() const -> std::string {
  std::string s = header;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

auto parse_store_text(const std::string& text, const std::string& path, const StoreFormat& format) -> StoreText {
  StoreText t;
  if (text.empty()) return t;
  std::size_t at = 0;
  std::size_t lineno = 0;
  for (std::size_t k = 0; k < header_lines(format) && at < text.size(); ++k) {
    const std::size_t end = text.find('\n', at);
    at = end == std::string::npos ? text.size() : end + 1;
    ++lineno;
  }
  t.header = text.substr(0, at);
  check_header(format, t.header, path);
  if (t.header.empty() || t.header.back() != '\n') {  // accepted without its last newline: put back
    t.header += '\n';
    t.rewrite = true;
  }
  t.complete = at;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) {  // a kill in the middle of an append: that result is made again
      t.rewrite = true;
      break;
    }
    std::string line = text.substr(at, end - at);
    at = end + 1;
    ++lineno;
    if (!(format.skip_empty_lines && line.empty())) {
      t.keys.push_back(read_line(format, line, StoreLine{path, lineno, t.lines.size()}));
      t.lines.push_back(std::move(line));
    }
    t.complete = at;
  }
  return t;
}

ResultStore::ResultStore(std::string path, StoreFormat format, bool restart) : path_(std::move(path)), format_(std::move(format)) {
  const fs::path target(path_);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) raise(errc::io, fmt::format("{}: cannot create the directory: {}", target.parent_path().string(), ec.message()));
  }
  remove_stale_temporaries(target.parent_path().string(), target.filename().string());  // of a killed rewrite
  const std::string text = !restart && fs::exists(target, ec) ? read_text(path_) : std::string();
  if (text.empty()) {
    write_durably(path_, format_.header);
  } else {
    StoreText t = parse_store_text(text, path_, format_);
    if (t.rewrite) write_durably(path_, t.kept());  // without a torn last line
    for (std::size_t k = 0; k < t.lines.size(); ++k) keep(std::move(t.lines[k]), std::move(t.keys[k]));
    resumed_ = lines_.size();
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) raise(errc::io, fmt::format("{}: cannot open the store for appending: {}", path_, std::strerror(errno)));
}

ResultStore::~ResultStore() {
  if (fd_ >= 0) ::close(fd_);
}

void ResultStore::keep(std::string line, std::string key) {
  first_.emplace(std::move(key), lines_.size());
  lines_.push_back(std::move(line));
}

void ResultStore::append(const std::string& line) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const std::string& named = path_.empty() ? std::string("(memory)") : path_;
  if (line.find('\n') != std::string::npos)
    raise(errc::bad_input, fmt::format("{}: a record is one line: '{}' holds a newline", named, shown(line)));
  std::string key = line;
  if (format_.read) key = read_line(format_, line, StoreLine{named, header_lines(format_) + lines_.size() + 1, lines_.size()});
  if (fd_ >= 0) {
    const std::string text = line + "\n";
    std::size_t done = 0;
    while (done < text.size()) {  // one write(2) in practice; the loop only guards short writes
      const ssize_t w = ::write(fd_, text.data() + done, text.size() - done);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) raise(errc::io, fmt::format("{}: cannot append a record: {}", path_, std::strerror(w < 0 ? errno : EIO)));
      done += static_cast<std::size_t>(w);
    }
    if (::fsync(fd_) != 0) raise(errc::io, fmt::format("{}: cannot sync a record: {}", path_, std::strerror(errno)));
  }
  keep(line, std::move(key));
}

auto ResultStore::find(const std::string& key) const -> std::optional<std::string> {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = first_.find(key);
  if (it == first_.end()) return std::nullopt;
  return lines_[it->second];
}

auto ResultStore::lines() const -> std::vector<std::string> {
  const std::lock_guard<std::mutex> lock(mutex_);
  return lines_;
}

auto ResultStore::size() const -> std::size_t {
  const std::lock_guard<std::mutex> lock(mutex_);
  return lines_.size();
}

}  // namespace terra::runtime
