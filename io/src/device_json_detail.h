// SPDX-License-Identifier: GPL-3.0-or-later
// The device object shared by DEVICE.json and params.json (internal to io).
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string_view>

#include "exofit/core/device_config.h"
#include "exofit/core/error.h"

namespace exofit::io::detail {

// Whether absent device fields take their defaults (DEVICE.json) or are errors (params.json).
enum class DeviceFields { DefaultsAllowed, AllRequired };

// The device's fields as a JSON object (no schema header), lengths mm, angles degrees.
nlohmann::json deviceObjectJson(const DeviceConfig& config);

// Parses the device object at JSON path `where`. Errors: InvalidParameters naming the field.
Result<DeviceConfig> parseDeviceObject(const nlohmann::json& object, std::string_view where,
                                       DeviceFields fields);

// Checks doc["units"] == {"length": "mm", "angle": "deg"}. Error: InvalidParameters.
Status requireMmDegUnits(const nlohmann::json& doc, std::string_view where);

// Refuses keys of `object` not in `known`. Error: InvalidParameters naming the key.
Status refuseUnknownKeys(const nlohmann::json& object,
                         std::initializer_list<std::string_view> known, std::string_view where);

// The same error with SchemaMismatch recoded as InvalidParameters (a field-level defect of a
// parameter or device file).
Error asParameterError(Error error);

}  // namespace exofit::io::detail
