// Little binary writer and bounds-checked reader for segheap's own file formats
// (snapshots, checkpoints). The reader never reads past `end` (the start of the trailing
// hash) and reports overruns as a truncated or corrupt file.
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.hpp"

namespace core {

struct ByteWriter {
  std::string out;
  template <class T>
  void put(const T& v) {
    out.append(reinterpret_cast<const char*>(static_cast<const void*>(&v)), sizeof v);
  }
  template <class Len = std::uint32_t>
  void str(const std::string& s) {
    put<Len>(static_cast<Len>(s.size()));
    out += s;
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    out.append(reinterpret_cast<const char*>(static_cast<const void*>(v.data())), v.size() * sizeof(T));
  }
};

struct ByteReader {
  const std::string& in;
  std::size_t pos = 0;
  std::size_t end = 0;  // first byte not to read
  std::string where;
  std::string what = "file";

  void need(std::size_t n) const {
    if (pos > end || n > end - pos) throw InputError(where, "truncated or corrupt " + what);
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(static_cast<void*>(&v), in.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  template <class Len = std::uint32_t>
  std::string str(std::size_t max_len = std::size_t(-1)) {
    const auto n = static_cast<std::size_t>(get<Len>());
    if (n > max_len) throw InputError(where, "corrupt " + what + " (implausible name length)");
    need(n);
    std::string s = in.substr(pos, n);
    pos += n;
    return s;
  }
  // A count of records of at least min_bytes each that must fit in what is left.
  std::size_t count(std::uint64_t n, std::size_t min_bytes) const {
    if (pos > end || n > (end - pos) / (min_bytes ? min_bytes : 1))
      throw InputError(where, "truncated or corrupt " + what + " (count larger than the file)");
    return static_cast<std::size_t>(n);
  }
  template <class T>
  void vec(std::vector<T>& v) {
    const std::size_t n = count(get<std::uint64_t>(), sizeof(T));
    v.resize(n);
    if (n) std::memcpy(static_cast<void*>(v.data()), in.data() + pos, n * sizeof(T));  // (data() may be null when empty)
    pos += n * sizeof(T);
  }
};

}  // namespace core
