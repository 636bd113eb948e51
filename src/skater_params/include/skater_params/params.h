// The workspace's one parameter reader (ROS-free). A node flattens its private namespace into a
// ParamMap of typed values (ros_params.h), reads it once through a ParamReader into its config
// struct and validates it there: a wrong type or a value out of range throws ParamError naming
// the resolved key, the value and the allowed range, at start-up, never mid-run.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace skater_params
{
/// A parameter that cannot be used; the message names the resolved key.
class ParamError : public std::invalid_argument
{
public:
  explicit ParamError(const std::string& what) : std::invalid_argument(what)
  {
  }
};

/// One parameter value as read from the parameter server.
struct ParamValue
{
  enum class Type
  {
    kBool,
    kInt,
    kDouble,
    kString,
    kOther  ///< a list or anything else no config reads
  } type = Type::kDouble;
  bool b = false;
  long i = 0;
  double d = 0.0;
  std::string s;

  static ParamValue ofDouble(double v);
  static ParamValue ofInt(long v);
  static ParamValue ofBool(bool v);
  static ParamValue ofString(const std::string& v);
  static ParamValue ofOther();
};
/// Flattened parameters, keys relative to the node's namespace ("motor/resistance").
using ParamMap = std::map<std::string, ParamValue>;

/// Text values as a user types them (tests, tools): "true"/"false" are booleans, an integer
/// literal an int, another number a double, anything else a string.
ParamMap parseStrings(const std::map<std::string, std::string>& text);

/// Typed, range-checked reading of a ParamMap. `prefix` is how keys appear in messages
/// (e.g. "/skater_driver/" or "~").
class ParamReader
{
public:
  explicit ParamReader(const ParamMap& params, std::string prefix = "") : p_(params), prefix_(std::move(prefix))
  {
  }

  /// The key as the user sees it in messages.
  std::string resolve(const std::string& key) const
  {
    return prefix_ + key;
  }
  /// The value of key, or nullptr if unset.
  const ParamValue* find(const std::string& key) const;
  const ParamMap& values() const
  {
    return p_;
  }

  /// The value converted; @throw ParamError naming the key when it has another type.
  double asDouble(const std::string& key, const ParamValue& v) const;  ///< int and double
  long asInt(const std::string& key, const ParamValue& v) const;       ///< an integral number
  bool asBool(const std::string& key, const ParamValue& v) const;      ///< true/false (or 0/1)
  std::string asString(const std::string& key, const ParamValue& v) const;

  /// key's value (def if unset) inside [lo, hi]. @throw ParamError naming key, value, range, unit.
  double real(const std::string& key, double def, double lo, double hi, const char* unit = "") const;
  int integer(const std::string& key, int def, int lo, int hi) const;
  bool boolean(const std::string& key, bool def) const;
  std::string str(const std::string& key, const std::string& def) const;

  /// Every key read by real/integer/boolean/str so far, with the value used: the given one, or
  /// the default when unset. With an empty map: every key a config knows, and its default (the
  /// shipped YAML files are tested against it).
  const ParamMap& used() const
  {
    return used_;
  }

private:
  const ParamMap& p_;
  std::string prefix_;
  mutable ParamMap used_;
};

/// A number as messages print it (shortest round trip of 6 digits: "0.0435", "1e-05").
std::string formatNumber(double v);

}  // namespace skater_params
