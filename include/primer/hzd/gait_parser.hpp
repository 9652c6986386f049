#pragma once
// The reader behind gait files (gait.hpp): `key: value` lines with their line numbers, typed
// access that names the file, line and field in every error, and the model-name lookups the
// parser and the gait design share.
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "primer/model/config.hpp"
#include "primer/model/errors.hpp"
#include "primer/model/model.hpp"

namespace primer {

namespace detail {

PRIMER_INLINE std::string baseName(const std::string& p);

struct GaitField {
  std::string value;
  int line = 0;
};

class GaitParser {
 public:
  PRIMER_INLINE GaitParser(const std::string& path, const std::string& text);

  PRIMER_INLINE std::string where(const std::string& key) const;
  bool has(const std::string& key) const { return fields_.count(key) > 0; }
  PRIMER_INLINE const std::string& get(const std::string& key);
  PRIMER_INLINE std::vector<std::string> words(const std::string& key);
  PRIMER_INLINE double number(const std::string& key, const std::string& text) const;
  PRIMER_INLINE std::vector<double> numbers(const std::string& key);
  PRIMER_INLINE std::vector<double> numbers(const std::string& key, std::size_t count);
  double scalar(const std::string& key) { return numbers(key, 1)[0]; }
  /// Fields never read (typos, or outputs that are not listed).
  PRIMER_INLINE void rejectUnused() const;
  const std::vector<GaitField>& swaps() const { return swaps_; }
  const std::vector<std::string>& keys() const { return order_; }
  void markUsed(const std::string& k) { used_.insert(k); }
  const std::string& path() const { return path_; }

  PRIMER_INLINE static std::string trim(const std::string& s);
  PRIMER_INLINE static std::string squeeze(const std::string& s);  // trims and collapses inner blanks

 private:
  std::string path_;
  std::map<std::string, GaitField> fields_;
  std::vector<std::string> order_;
  std::set<std::string> used_;
  std::vector<GaitField> swaps_;
};

PRIMER_INLINE Eigen::MatrixXd gainMatrix(GaitParser& p, const std::string& key, int n);

}  // namespace detail

#if PRIMER_DEFINITIONS

namespace detail {

PRIMER_INLINE std::string baseName(const std::string& p) {
  const auto k = p.find_last_of('/');
  return k == std::string::npos ? p : p.substr(k + 1);
}

PRIMER_INLINE GaitParser::GaitParser(const std::string& path, const std::string& text) : path_(path) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    if (trim(line).empty()) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos)
      throw ModelError(path_ + ":" + std::to_string(n) + ": expected 'key: value', got '" + trim(line) + "'");
    std::string key = squeeze(line.substr(0, colon));
    const std::string value = trim(line.substr(colon + 1));
    if (key.empty()) throw ModelError(path_ + ":" + std::to_string(n) + ": empty field name");
    if (key == "swap") {
      swaps_.push_back({value, n});
      continue;
    }
    if (fields_.count(key))
      throw ModelError(path_ + ":" + std::to_string(n) + ": field '" + key + "' given twice (first on line " +
                       std::to_string(fields_[key].line) + ")");
    fields_[key] = {value, n};
    order_.push_back(key);
  }
}

PRIMER_INLINE std::string GaitParser::where(const std::string& key) const {
  auto it = fields_.find(key);
  return path_ + (it != fields_.end() ? ":" + std::to_string(it->second.line) : std::string()) +
         ": field '" + key + "'";
}

PRIMER_INLINE const std::string& GaitParser::get(const std::string& key) {
  auto it = fields_.find(key);
  if (it == fields_.end()) throw ModelError(path_ + ": missing field '" + key + "'");
  used_.insert(key);
  return it->second.value;
}

PRIMER_INLINE std::vector<std::string> GaitParser::words(const std::string& key) {
  std::istringstream in(get(key));
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  if (w.empty()) throw ModelError(where(key) + ": no value");
  return w;
}

PRIMER_INLINE double GaitParser::number(const std::string& key, const std::string& text) const {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
    throw ModelError(where(key) + ": '" + text + "' is not a finite number");
  return v;
}

PRIMER_INLINE std::vector<double> GaitParser::numbers(const std::string& key) {
  std::vector<double> v;
  for (const auto& w : words(key)) v.push_back(number(key, w));
  return v;
}

PRIMER_INLINE std::vector<double> GaitParser::numbers(const std::string& key, std::size_t count) {
  auto v = numbers(key);
  if (v.size() != count)
    throw ModelError(where(key) + ": expected " + std::to_string(count) + " numbers, got " +
                     std::to_string(v.size()));
  return v;
}

PRIMER_INLINE void GaitParser::rejectUnused() const {
  for (const auto& k : order_)
    if (!used_.count(k)) throw ModelError(where(k) + ": unknown field");
}

PRIMER_INLINE std::string GaitParser::trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

PRIMER_INLINE std::string GaitParser::squeeze(const std::string& s) {
  std::istringstream in(s);
  std::string out, w;
  while (in >> w) out += (out.empty() ? "" : " ") + w;
  return out;
}

PRIMER_INLINE Eigen::MatrixXd gainMatrix(GaitParser& p, const std::string& key, int n) {
  const auto v = p.numbers(key);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  if (v.size() == 1) K.diagonal().setConstant(v[0]);
  else if (int(v.size()) == n) for (int i = 0; i < n; ++i) K(i, i) = v[i];
  else if (int(v.size()) == n * n) for (int i = 0; i < n * n; ++i) K(i / n, i % n) = v[i];
  else
    throw ModelError(p.where(key) + ": expected 1, " + std::to_string(n) + " or " + std::to_string(n * n) +
                     " numbers, got " + std::to_string(v.size()));
  const Eigen::MatrixXd Ks = 0.5 * (K + K.transpose());
  if (Eigen::LLT<Eigen::MatrixXd>(Ks).info() != Eigen::Success)
    throw ModelError(p.where(key) + ": gain matrix must be positive definite");
  return K;
}

}  // namespace detail

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
