// A ros::NodeHandle's parameters as a skater_params::ParamMap (header only: the nodes link
// roscpp, the reader does not).
#pragma once

#include "skater_params/params.h"

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

namespace skater_params
{
/// Adds `v` under `prefix` to out, structs flattened with '/' (lists become kOther: no config
/// reads one, and reading it names the key).
inline void flatten(const std::string& prefix, XmlRpc::XmlRpcValue& v, ParamMap& out)
{
  switch (v.getType())
  {
    case XmlRpc::XmlRpcValue::TypeStruct:
      for (auto it = v.begin(); it != v.end(); ++it)
        flatten(prefix.empty() ? it->first : prefix + "/" + it->first, it->second, out);
      break;
    case XmlRpc::XmlRpcValue::TypeBoolean:
      out[prefix] = ParamValue::ofBool(bool(v));
      break;
    case XmlRpc::XmlRpcValue::TypeInt:
      out[prefix] = ParamValue::ofInt(int(v));
      break;
    case XmlRpc::XmlRpcValue::TypeDouble:
      out[prefix] = ParamValue::ofDouble(double(v));
      break;
    case XmlRpc::XmlRpcValue::TypeString:
      out[prefix] = ParamValue::ofString(std::string(v));
      break;
    default:
      out[prefix] = ParamValue::ofOther();
  }
}

/// Every parameter under the node handle's namespace, keys relative to it.
inline ParamMap readNamespace(const ros::NodeHandle& nh)
{
  ParamMap m;
  XmlRpc::XmlRpcValue all;
  if (nh.getParam("", all) && all.getType() == XmlRpc::XmlRpcValue::TypeStruct)
    flatten("", all, m);
  return m;
}
}  // namespace skater_params
