#pragma once
// Bytes <-> sslrl's wire types, for every message sslrl sends or receives. Decoders never throw
// and never crash on any input (fuzzed: tests/net/fuzz/): they return std::nullopt for bytes
// that are not a complete message of the expected type (truncated, wrong type, missing
// required fields) or that are longer than kMaxMessageBytes.

#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include "net/wire_types.hpp"

namespace sslrl::net {

// Larger datagrams are refused unread: the biggest message sslrl expects (a vision frame
// with 32 robots and geometry) is under 3 KiB.
inline constexpr std::size_t kMaxMessageBytes = 16 * 1024;

using Bytes = std::span<const char>;

std::string encode(const VisionPacket& p);
std::string encode(const RobotControl& c);
std::string encode(const RobotControlResponse& r);
std::string encode(const SimulatorCommand& c);
std::string encode(const SimulatorResponse& r);
std::string encode(const GrsimPacket& p);
std::string encode(const Referee& r);

std::optional<VisionPacket> decode_vision(Bytes bytes);
std::optional<RobotControl> decode_robot_control(Bytes bytes);
std::optional<RobotControlResponse> decode_robot_control_response(Bytes bytes);
std::optional<SimulatorCommand> decode_simulator_command(Bytes bytes);
std::optional<SimulatorResponse> decode_simulator_response(Bytes bytes);
std::optional<GrsimPacket> decode_grsim(Bytes bytes);
std::optional<Referee> decode_referee(Bytes bytes);

}  // namespace sslrl::net
