#pragma once
// Minimal streaming JSON writer for metrics.json: objects, arrays, strings, numbers.
// Non-finite numbers become null (JSON has no NaN); numbers keep 10 significant digits.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace lvo::eval {

class JsonWriter {
 public:
  void begin_object(const std::string& key = "") { open(key, '{'); }
  void end_object() { close('}'); }
  void begin_array(const std::string& key = "") { open(key, '['); }
  void end_array() { close(']'); }
  void number(const std::string& key, double v) { value(key, format_number(v)); }
  void integer(const std::string& key, long long v) { value(key, std::to_string(v)); }
  void string(const std::string& key, const std::string& v) { value(key, quote(v)); }
  void boolean(const std::string& key, bool v) { value(key, v ? "true" : "false"); }
  void null(const std::string& key) { value(key, "null"); }
  const std::string& text() const { return out_; }

  static std::string format_number(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.10g", v);
    return buf;
  }
  static std::string quote(const std::string& s) {
    std::string q = "\"";
    for (unsigned char c : s) {
      if (c == '"' || c == '\\') {
        q += '\\';
        q += static_cast<char>(c);
      } else if (c == '\n') q += "\\n";
      else if (c < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof(buf), "\\u%04x", c);
        q += buf;
      } else {
        q += static_cast<char>(c);
      }
    }
    return q + "\"";
  }

 private:
  void separator() {
    if (!first_.empty()) {
      if (!first_.back()) out_ += ',';
      first_.back() = false;
      out_ += '\n' + std::string(2 * first_.size(), ' ');
    }
  }
  void value(const std::string& key, const std::string& text) {
    separator();
    if (!key.empty()) out_ += quote(key) + ": ";
    out_ += text;
  }
  void open(const std::string& key, char bracket) {
    value(key, std::string(1, bracket));
    first_.push_back(true);
  }
  void close(char bracket) {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) out_ += '\n' + std::string(2 * first_.size(), ' ');
    out_ += bracket;
    if (first_.empty()) out_ += '\n';
  }
  std::string out_;
  std::vector<bool> first_;  ///< per open container: no element written yet
};

}  // namespace lvo::eval
