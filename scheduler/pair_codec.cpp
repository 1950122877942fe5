// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the bytes of pair results inside MPI messages.
#include "scheduler/pair_codec.h"

#include <cstring>
#include <type_traits>

#include "core/common/errors.h"

namespace topomorph::scheduler {
namespace {

// Every rank runs the same binary on the same kind of machine, so trivially copyable values are
// copied as they are in memory (x86-64: little-endian).
class Writer {
 public:
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    out_ += s;
  }
  template <typename T>
  void put_vector(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    if (!v.empty()) out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(const std::string& in) : in_(in) {}
  template <typename T>
  T get() {
    T v;
    need(sizeof v);
    std::memcpy(&v, in_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s = in_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  template <typename T>
  std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    TOPOMORPH_CHECK(n <= (in_.size() - pos_) / sizeof(T), "result message: vector longer than the message");
    std::vector<T> v(n);
    if (n > 0) std::memcpy(static_cast<void*>(v.data()), in_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  [[nodiscard]] bool done() const { return pos_ == in_.size(); }

 private:
  void need(std::size_t n) const { TOPOMORPH_CHECK(n <= in_.size() - pos_, "result message truncated"); }
  const std::string& in_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string encode_results(const std::vector<storage::PairResult>& results) {
  Writer w;
  w.put<std::uint64_t>(results.size());
  for (const auto& r : results) {
    w.put(r.source);
    w.put(r.target);
    w.put<std::uint8_t>(r.ok ? 1 : 0);
    w.put<std::uint8_t>(r.reversed ? 1 : 0);
    for (double d : {r.energy, r.energy_forward, r.energy_backward, r.deformation, r.connectivity, r.split, r.seconds}) w.put(d);
    w.put_string(r.error);
    w.put_vector(r.part_pairs);
    w.put_vector(r.unmatched);
  }
  return w.take();
}

std::vector<storage::PairResult> decode_results(const std::string& bytes) {
  Reader rd(bytes);
  const auto n = rd.get<std::uint64_t>();
  std::vector<storage::PairResult> out;
  for (std::uint64_t k = 0; k < n; ++k) {
    storage::PairResult r;
    r.source = rd.get<std::uint32_t>();
    r.target = rd.get<std::uint32_t>();
    r.ok = rd.get<std::uint8_t>() != 0;
    r.reversed = rd.get<std::uint8_t>() != 0;
    for (double* d : {&r.energy, &r.energy_forward, &r.energy_backward, &r.deformation, &r.connectivity, &r.split, &r.seconds})
      *d = rd.get<double>();
    r.error = rd.get_string();
    r.part_pairs = rd.get_vector<storage::schema::PartPairRow>();
    r.unmatched = rd.get_vector<storage::schema::UnmatchedRow>();
    out.push_back(std::move(r));
  }
  TOPOMORPH_CHECK(rd.done(), "result message has trailing bytes");
  return out;
}

}  // namespace topomorph::scheduler
