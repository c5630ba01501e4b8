// Reading a robot configuration (TOML) into hal::RobotConfig, and the one built into the
// programs (assets/robot/nomad200.toml).
#pragma once

#include <string>
#include <string_view>

#include "hal/robot_config.hpp"

namespace magellan::hal::io {

// Parses a robot configuration (TOML). Throws ConfigError naming file, line and key.
RobotConfig parse_robot_config(std::string_view toml_text, const std::string& source_name);
RobotConfig load_robot_config(const std::string& path);
// The configuration built into the programs (assets/robot/nomad200.toml).
RobotConfig default_robot_config();

}  // namespace magellan::hal::io
