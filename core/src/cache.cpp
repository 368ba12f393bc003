#include "throwkit/cache.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "throwkit/error.hpp"
#include "throwkit/input_file.hpp"

namespace throwkit {
namespace fs = std::filesystem;

std::string default_cache_dir() {
  if (const char* d = std::getenv("THROWKIT_CACHE_DIR"); d && *d) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/throwkit";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/throwkit";
  return (fs::temp_directory_path() / "throwkit-cache").string();
}

Hasher& Hasher::add(const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    a_ = (a_ ^ p[i]) * 0x100000001b3ULL;
    b_ = (b_ ^ p[i]) * 0x100000001b3ULL;
    b_ ^= b_ >> 29;
  }
  return *this;
}
Hasher& Hasher::add(double v) {
  if (v == 0) v = 0;  // +0 and -0 hash alike
  return add(&v, sizeof v);
}
Hasher& Hasher::add(std::int64_t v) { return add(&v, sizeof v); }
Hasher& Hasher::add(const std::string& s) {
  add(static_cast<std::int64_t>(s.size()));
  return add(s.data(), s.size());
}
Hasher& Hasher::add(const std::vector<double>& v) {
  add(static_cast<std::int64_t>(v.size()));
  for (double d : v) add(d);
  return *this;
}
std::string Hasher::hex() const {
  char buf[33];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(a_),
                static_cast<unsigned long long>(b_));
  return buf;
}

std::uint64_t checksum64(const void* data, std::size_t n) {
  // FNV-1a over 8-byte words mixed with a murmur finaliser: fast, order-sensitive.
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint64_t h = 0x9e3779b97f4a7c15ULL ^ n;
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * 0xff51afd7ed558ccdULL;
    h ^= h >> 32;
  }
  for (; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}

static const char kMagic[8] = {'T', 'H', 'R', 'O', 'W', 'K', 'I', 'T'};

std::string cache_path(const std::string& dir, const std::string& kind, const std::string& key) {
  return (fs::path(dir) / (kind + "-" + key + ".bin")).string();
}

CacheRead cache_read(const std::string& path, const std::string& kind, std::uint32_t version,
                     const std::string& key) {
  CacheRead r;
  std::error_code ec;
  // a writer killed mid-write (kill -9) left its path.tmp.<pid>: the next reader removes it
  remove_stale_temporaries(fs::path(path).parent_path().string());
  if (!fs::exists(fs::symlink_status(path, ec))) {
    r.reason = "missing";
    return r;
  }
  std::string all;
  try {
    all = read_input_file(path, kMaxCacheBytes, "cache file");
  } catch (const Error& e) {
    r.reason = e.what();  // not a regular file, too large, unreadable: a miss that says why
    return r;
  }
  std::size_t pos = 0;
  auto take = [&](void* dst, std::size_t n) {
    if (pos + n > all.size()) return false;
    std::memcpy(dst, all.data() + pos, n);
    pos += n;
    return true;
  };
  char magic[8];
  if (!take(magic, 8)) return r.reason = "truncated header", r;
  if (std::memcmp(magic, kMagic, 8) != 0) return r.reason = "not a throwkit cache file (bad magic)", r;
  std::uint32_t v = 0, klen = 0, keylen = 0;
  if (!take(&v, 4)) return r.reason = "truncated header", r;
  if (v != version)
    return r.reason = "format version " + std::to_string(v) + " != " + std::to_string(version), r;
  if (!take(&klen, 4) || klen > 256) return r.reason = "truncated or corrupt header", r;
  std::string k(klen, '\0');
  if (!take(k.data(), klen)) return r.reason = "truncated header", r;
  if (k != kind) return r.reason = "kind '" + k + "' != '" + kind + "'", r;
  if (!take(&keylen, 4) || keylen > 256) return r.reason = "truncated or corrupt header", r;
  std::string key_in(keylen, '\0');
  if (!take(key_in.data(), keylen)) return r.reason = "truncated header", r;
  if (key_in != key) return r.reason = "stale: key " + key_in + " != " + key, r;
  std::uint64_t size = 0, sum = 0;
  if (!take(&size, 8) || !take(&sum, 8)) return r.reason = "truncated header", r;
  if (all.size() - pos != size)
    return r.reason = "truncated payload (" + std::to_string(all.size() - pos) + " of " +
                      std::to_string(size) + " bytes)", r;
  if (checksum64(all.data() + pos, size) != sum) return r.reason = "checksum mismatch (corrupt)", r;
  r.payload.assign(all.begin() + static_cast<std::ptrdiff_t>(pos), all.end());
  r.hit = true;
  return r;
}

void cache_write(const std::string& path, const std::string& kind, std::uint32_t version,
                 const std::string& key, const std::vector<char>& payload) {
  fs::path p(path);
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) throw Error("cache: cannot create folder " + p.parent_path().string() + ": " + ec.message() +
                      " (set THROWKIT_CACHE_DIR or cache_dir to a writable folder)");
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cache: cannot write " + tmp + " (set THROWKIT_CACHE_DIR to a writable folder)");
    auto put32 = [&](std::uint32_t x) { out.write(reinterpret_cast<const char*>(&x), 4); };
    auto put64 = [&](std::uint64_t x) { out.write(reinterpret_cast<const char*>(&x), 8); };
    out.write(kMagic, 8);
    put32(version);
    put32(static_cast<std::uint32_t>(kind.size()));
    out.write(kind.data(), static_cast<std::streamsize>(kind.size()));
    put32(static_cast<std::uint32_t>(key.size()));
    out.write(key.data(), static_cast<std::streamsize>(key.size()));
    put64(payload.size());
    put64(checksum64(payload.data(), payload.size()));
    out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    out.flush();
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      throw Error("cache: write failed for " + tmp + " (disk full?); the temporary file was removed");
    }
  }
  if (fs::is_directory(path, ec)) {
    fs::remove(tmp, ec);
    throw Error("cache: " + path + " is a directory, not a cache file; remove it (or set THROWKIT_CACHE_DIR "
                "to another folder)");
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    throw Error("cache: cannot rename " + tmp + " to " + path + ": " + why);
  }
}

int remove_stale_temporaries(const std::string& dir) {
  int removed = 0;
  std::error_code ec;
  if (dir.empty()) return 0;
  try {
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const auto k = name.rfind(".tmp.");
    if (k == std::string::npos || k + 5 >= name.size()) continue;
    const std::string digits = name.substr(k + 5);
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::stol(digits);
    // ESRCH: no such process (EPERM: it exists under another user; keep its file)
    if (pid <= 0 || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    if (e.is_regular_file(rm) && fs::remove(e.path(), rm)) ++removed;
  }
  } catch (const fs::filesystem_error&) {
    // the folder changed or became unreadable while listed: leave the rest for the next reader
  }
  return removed;
}

void ByteReader::get_bytes(void* p, std::size_t n) {
  // n > size - pos, not pos + n > size: a count read from a corrupt payload may wrap around
  if (n > buf_.size() - pos_) throw Error("cache: truncated payload");
  if (n == 0) return;  // an empty array's data() may be null, which memcpy must not get (UBSan)
  std::memcpy(p, buf_.data() + pos_, n);
  pos_ += n;
}

}  // namespace throwkit
