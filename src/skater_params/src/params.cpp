// ParamValue, ParamReader and their messages (params.h).
#include "skater_params/params.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace skater_params
{
std::string formatNumber(double v)
{
  std::ostringstream os;
  os << v;
  return os.str();
}

ParamValue ParamValue::ofDouble(double v)
{
  ParamValue p;
  p.type = Type::kDouble;
  p.d = v;
  return p;
}
ParamValue ParamValue::ofInt(long v)
{
  ParamValue p;
  p.type = Type::kInt;
  p.i = v;
  return p;
}
ParamValue ParamValue::ofBool(bool v)
{
  ParamValue p;
  p.type = Type::kBool;
  p.b = v;
  return p;
}
ParamValue ParamValue::ofString(const std::string& v)
{
  ParamValue p;
  p.type = Type::kString;
  p.s = v;
  return p;
}
ParamValue ParamValue::ofOther()
{
  ParamValue p;
  p.type = Type::kOther;
  return p;
}

ParamMap parseStrings(const std::map<std::string, std::string>& text)
{
  ParamMap m;
  for (const auto& kv : text)
  {
    const std::string& t = kv.second;
    if (t == "true" || t == "false")
    {
      m[kv.first] = ParamValue::ofBool(t == "true");
      continue;
    }
    char* end = nullptr;
    const long i = t.empty() ? 0 : std::strtol(t.c_str(), &end, 10);
    if (!t.empty() && end && *end == '\0')
    {
      m[kv.first] = ParamValue::ofInt(i);
      continue;
    }
    const double d = t.empty() ? 0.0 : std::strtod(t.c_str(), &end);
    if (!t.empty() && end && *end == '\0')
      m[kv.first] = ParamValue::ofDouble(d);
    else
      m[kv.first] = ParamValue::ofString(t);
  }
  return m;
}

namespace
{
std::string shown(const ParamValue& v)
{
  switch (v.type)
  {
    case ParamValue::Type::kBool:
      return v.b ? "true" : "false";
    case ParamValue::Type::kInt:
      return std::to_string(v.i);
    case ParamValue::Type::kDouble:
      return formatNumber(v.d);
    case ParamValue::Type::kString:
      return "'" + v.s + "'";
    default:
      return "a list";
  }
}
}  // namespace

const ParamValue* ParamReader::find(const std::string& key) const
{
  const auto it = p_.find(key);
  return it == p_.end() ? nullptr : &it->second;
}

double ParamReader::asDouble(const std::string& key, const ParamValue& v) const
{
  if (v.type == ParamValue::Type::kDouble)
    return v.d;
  if (v.type == ParamValue::Type::kInt)
    return double(v.i);
  throw ParamError("parameter '" + resolve(key) + "' = " + shown(v) + " is not a number");
}

long ParamReader::asInt(const std::string& key, const ParamValue& v) const
{
  if (v.type == ParamValue::Type::kInt)
    return v.i;
  const double d = asDouble(key, v);
  if (!std::isfinite(d) || d != std::floor(d) || std::abs(d) > 9e15)
    throw ParamError("parameter '" + resolve(key) + "' = " + formatNumber(d) + " is not an integer");
  return long(d);
}

bool ParamReader::asBool(const std::string& key, const ParamValue& v) const
{
  if (v.type == ParamValue::Type::kBool)
    return v.b;
  if (v.type == ParamValue::Type::kInt && (v.i == 0 || v.i == 1))
    return v.i == 1;
  throw ParamError("parameter '" + resolve(key) + "' = " + shown(v) + " is not a boolean (true or false)");
}

std::string ParamReader::asString(const std::string& key, const ParamValue& v) const
{
  if (v.type != ParamValue::Type::kString)
    throw ParamError("parameter '" + resolve(key) + "' = " + shown(v) + " is not a string");
  return v.s;
}

double ParamReader::real(const std::string& key, double def, double lo, double hi, const char* unit) const
{
  const ParamValue* p = find(key);
  const double v = p ? asDouble(key, *p) : def;
  used_[key] = ParamValue::ofDouble(v);
  if (!(std::isfinite(v) && v >= lo && v <= hi))
    throw ParamError("parameter '" + resolve(key) + "' = " + formatNumber(v) + " outside the allowed range [" +
                     formatNumber(lo) + ", " + formatNumber(hi) + "]" + (*unit ? std::string(" ") + unit : ""));
  return v;
}

int ParamReader::integer(const std::string& key, int def, int lo, int hi) const
{
  const ParamValue* p = find(key);
  const long v = p ? asInt(key, *p) : def;
  used_[key] = ParamValue::ofInt(v);
  if (v < lo || v > hi)
    throw ParamError("parameter '" + resolve(key) + "' = " + std::to_string(v) + " outside the allowed range [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return int(v);
}

bool ParamReader::boolean(const std::string& key, bool def) const
{
  const ParamValue* p = find(key);
  const bool v = p ? asBool(key, *p) : def;
  used_[key] = ParamValue::ofBool(v);
  return v;
}

std::string ParamReader::str(const std::string& key, const std::string& def) const
{
  const ParamValue* p = find(key);
  const std::string v = p ? asString(key, *p) : def;
  used_[key] = ParamValue::ofString(v);
  return v;
}

}  // namespace skater_params
