#pragma once
// Content-addressed cache of offline artifacts (BRT, hedgehog). The key is a hash of every input;
// files are written atomically (temp file + rename) with a versioned header and a checksum of the
// payload. A missing, stale, corrupt or truncated file reads as a miss with a reason, so the
// caller rebuilds (and warns); it is never trusted.
//
// File layout: "THROWKIT" magic (8 bytes) | format version u32 | kind length u32 | kind |
// key length u32 | key | payload size u64 | payload checksum u64 | payload.
#include <cstdint>
#include <string>
#include <vector>

namespace throwkit {

/// $THROWKIT_CACHE_DIR, else $XDG_CACHE_HOME/throwkit, else $HOME/.cache/throwkit.
std::string default_cache_dir();

/// 128-bit FNV-1a style hash builder for cache keys. Add every input that changes the artifact.
class Hasher {
 public:
  Hasher& add(const void* data, std::size_t n);
  Hasher& add(double v);
  Hasher& add(std::int64_t v);
  Hasher& add(const std::string& s);
  Hasher& add(const std::vector<double>& v);
  std::string hex() const;  ///< 32 hex digits

 private:
  std::uint64_t a_ = 0xcbf29ce484222325ULL, b_ = 0x84222325cbf29ce4ULL;
};

std::uint64_t checksum64(const void* data, std::size_t n);

struct CacheRead {
  bool hit = false;
  std::string reason;  ///< why not: "missing", "bad magic", "version 1 != 2", "truncated", ...
  std::vector<char> payload;
};

std::string cache_path(const std::string& dir, const std::string& kind, const std::string& key);
/// Reads a cache file: a miss with the reason when it is missing, not a regular file (a FIFO, a
/// device, a directory: read_input_file), larger than kMaxCacheBytes, of another kind, version or
/// key, truncated or corrupt. Removes the folder's stale temporaries first.
CacheRead cache_read(const std::string& path, const std::string& kind, std::uint32_t version,
                     const std::string& key);
/// Creates the folder if needed; writes path.tmp.`<pid>` and renames it over path. Throws
/// throwkit::Error (the temporary file removed) when the folder cannot be created, the write
/// fails (disk full), path is a directory or the rename fails.
void cache_write(const std::string& path, const std::string& kind, std::uint32_t version,
                 const std::string& key, const std::vector<char>& payload);

/// Removes `dir`'s temporary files (*.tmp.`<pid>`) whose writer process no longer exists (killed
/// mid-write); returns how many. Files of live processes are kept.
int remove_stale_temporaries(const std::string& dir);

/// Little helpers to (de)serialise plain data into a payload.
class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    const char* p = reinterpret_cast<const char*>(&v);
    buf.insert(buf.end(), p, p + sizeof(T));
  }
  void put_bytes(const void* p, std::size_t n) {
    buf.insert(buf.end(), static_cast<const char*>(p), static_cast<const char*>(p) + n);
  }
  std::vector<char> buf;
};

class ByteReader {
 public:
  explicit ByteReader(const std::vector<char>& b) : buf_(b) {}
  /// Throws throwkit::Error("truncated payload") when reading past the end.
  template <class T>
  T get() {
    T v;
    get_bytes(&v, sizeof(T));
    return v;
  }
  void get_bytes(void* p, std::size_t n);
  bool at_end() const { return pos_ == buf_.size(); }

 private:
  const std::vector<char>& buf_;
  std::size_t pos_ = 0;
};

}  // namespace throwkit
