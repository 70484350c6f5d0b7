#pragma once
#include <cstdint>

#include "builtin_interfaces/msg/Time.h"

namespace hopnav::messages {

constexpr std::int64_t kNanosPerSecond = 1000000000;

inline std::int64_t to_nanoseconds(const builtin_interfaces::msg::Time& t) {
  return static_cast<std::int64_t>(t.sec()) * kNanosPerSecond + static_cast<std::int64_t>(t.nanosec());
}

inline builtin_interfaces::msg::Time to_stamp(std::int64_t t_ns) {
  builtin_interfaces::msg::Time t;
  std::int64_t sec = t_ns / kNanosPerSecond, nanos = t_ns % kNanosPerSecond;
  if (nanos < 0) nanos += kNanosPerSecond, --sec;  // ROS: nanosec is always in [0, 1e9)
  t.sec(static_cast<std::int32_t>(sec));
  t.nanosec(static_cast<std::uint32_t>(nanos));
  return t;
}

}  // namespace hopnav::messages
