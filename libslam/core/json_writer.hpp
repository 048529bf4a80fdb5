#pragma once
// A small streaming JSON writer: objects, arrays, escaped strings, numbers. A non-finite
// number is written as null and its key path is recorded (non_finite()), so the caller can
// warn; the output is always valid JSON.
#include <string>
#include <string_view>
#include <vector>

namespace slam {

class JsonWriter {
 public:
  JsonWriter& begin_object(std::string_view key = {});
  JsonWriter& end_object();
  JsonWriter& begin_array(std::string_view key = {});
  JsonWriter& end_array();
  JsonWriter& value(std::string_view key, double v, int decimals = 6);
  JsonWriter& value(std::string_view key, long long v);
  JsonWriter& value(std::string_view key, int v) { return value(key, static_cast<long long>(v)); }
  JsonWriter& value(std::string_view key, std::size_t v) {
    return value(key, static_cast<long long>(v));
  }
  JsonWriter& value(std::string_view key, bool v);
  JsonWriter& value(std::string_view key, std::string_view v);
  JsonWriter& value(std::string_view key, const char* v) { return value(key, std::string_view(v)); }
  /// An array element (key empty).
  JsonWriter& element(std::string_view v) { return value({}, v); }

  /// The text; precondition: every object and array closed.
  std::string str() const { return out_ + "\n"; }
  /// Key paths ("maps.optimized.submap_ate_rms") of the values written as null.
  const std::vector<std::string>& non_finite() const { return non_finite_; }

 private:
  void key(std::string_view k);
  JsonWriter& open(char bracket, std::string_view k);
  JsonWriter& close(char bracket);
  void quote(std::string_view s);
  std::string out_;
  std::vector<std::string> path_;
  std::vector<bool> first_;  ///< per open container: nothing written into it yet
  std::vector<std::string> non_finite_;
};

}  // namespace slam
