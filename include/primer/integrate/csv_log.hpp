#pragma once
// Minimal CSV writer for simulation logs: one header row, then rows of doubles at full precision
// (17 significant digits: a value read back is the value written). A row is built from any mix of
// doubles and Eigen vectors (t, state, inputs, GRF, ...); its width must match the header, so a
// mislabelled column fails loudly instead of shifting the file. A failed write (a full disk, a
// removed folder) throws Error naming the file; close() reports one that shows only at the flush.
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "primer/model/config.hpp"
#include "primer/model/errors.hpp"

namespace primer {

class CsvLog {
 public:
  CsvLog() = default;
  CsvLog(const std::string& path, const std::vector<std::string>& header) { open(path, header); }

  PRIMER_INLINE void open(const std::string& path, const std::vector<std::string>& header);
  bool isOpen() const { return out_.is_open(); }
  std::size_t width() const { return width_; }

  /// Appends a row from doubles and Eigen vectors, in order.
  template <class... Parts>
  void row(const Parts&... parts) {
    if (!out_.is_open()) throw Error("CsvLog: row() before open()");
    n_ = 0;
    buf_.clear();
    (put(parts), ...);
    if (n_ != width_)  // nothing written: the file stays well-formed
      throw InputError(path_ + ": row has " + std::to_string(n_) + " values, header has " +
                       std::to_string(width_));
    buf_ += '\n';
    out_ << buf_;
    if (!out_) throw Error(path_ + ": write failed");
  }

  /// Flushes and closes the file; throws Error naming it if anything could not be written.
  PRIMER_INLINE void close();

  /// Header names "prefix[name]" for a list of names (e.g. coordinate names).
  PRIMER_INLINE static std::vector<std::string> names(const std::string& prefix, const std::vector<std::string>& n);

 private:
  PRIMER_INLINE void value(double v);
  void put(double v) { value(v); }
  void put(int v) { value(double(v)); }
  template <class Derived>
  void put(const Eigen::MatrixBase<Derived>& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) value(double(v(i)));
  }

  std::ofstream out_;
  std::string path_, buf_;
  std::size_t width_ = 0, n_ = 0;
};

/// Concatenates header pieces.
PRIMER_INLINE std::vector<std::string> concatNames(std::initializer_list<std::vector<std::string>> parts);

#if PRIMER_DEFINITIONS

PRIMER_INLINE void CsvLog::open(const std::string& path, const std::vector<std::string>& header) {
  out_.open(path);
  if (!out_) throw Error(path + ": cannot open for writing");
  path_ = path;
  width_ = header.size();
  for (std::size_t i = 0; i < header.size(); ++i) out_ << (i ? "," : "") << header[i];
  out_ << '\n';
}

PRIMER_INLINE void CsvLog::close() {
  if (!out_.is_open()) return;
  out_.flush();
  const bool ok = bool(out_);
  out_.close();
  if (!ok || out_.fail()) throw Error(path_ + ": write failed");
}

PRIMER_INLINE std::vector<std::string> CsvLog::names(const std::string& prefix, const std::vector<std::string>& n) {
  std::vector<std::string> out;
  for (const auto& s : n) out.push_back(prefix + s);
  return out;
}

PRIMER_INLINE void CsvLog::value(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  if (n_) buf_ += ',';
  buf_ += buf;
  ++n_;
}

PRIMER_INLINE std::vector<std::string> concatNames(std::initializer_list<std::vector<std::string>> parts) {
  std::vector<std::string> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
