// SPDX-License-Identifier: GPL-3.0-or-later
// The device configuration file DEVICE.json ("exofit.device", schema version 1; documented in
// docs/kinematics.md): design offsets, A3 ring, joint ranges, clavicle lock and SSM design,
// every field optional with the documented defaults. Lengths mm, angles degrees.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "exofit/core/device_config.h"
#include "exofit/core/error.h"

namespace exofit::io {

inline constexpr int kDeviceSchemaVersion = 1;

// The configuration as a complete DEVICE.json text (every field written).
std::string deviceConfigToJson(const DeviceConfig& config);

// Parses a DEVICE.json text; absent fields keep DeviceConfig's defaults. Errors: MalformedFile
// (not JSON), SchemaMismatch (wrong schema name or version), InvalidParameters (missing units,
// a unit other than mm/deg, an unknown or mistyped field, an out-of-range value; each names
// the field).
Result<DeviceConfig> deviceConfigFromJson(std::string_view text);

// Reads a DEVICE.json file. Errors: as deviceConfigFromJson, plus FileNotFound, FileUnreadable.
Result<DeviceConfig> readDeviceConfig(const std::filesystem::path& path);

// Writes a DEVICE.json file atomically. Errors: OutputWriteFailed.
Status writeDeviceConfig(const std::filesystem::path& path, const DeviceConfig& config);

}  // namespace exofit::io
