// Name-based view of the protocol's frames: DBC message/signal names mapped to raw (unscaled)
// integer values, going through the typed codec. Used by the golden-vector tool, the cantools
// cross-check and logging/diagnostics. Allocates: not for the real-time loop.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "skater_can/codec.h"

namespace skater_can
{
/// DBC signal name -> raw value (as cantools decode(..., scaling=False) reports it).
using SignalMap = std::map<std::string, int64_t>;

/// DBC message name of a frame's id ("Command", "Sensor", "Heartbeat", "Emergency"), or "".
std::string messageName(const Frame& frame);

/// Decodes a protocol frame into its DBC message name and raw signal values.
Result toSignals(const Frame& frame, std::string& message, SignalMap& signals);

/// Encodes DBC raw signal values of `message` into a frame. Every signal of the message must
/// be present and no other; a missing/unknown name gives kOutOfRange with field = the name.
Result fromSignals(const std::string& message, const SignalMap& signals, Frame& frame);

}  // namespace skater_can
