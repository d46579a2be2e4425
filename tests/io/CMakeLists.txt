# SPDX-License-Identifier: GPL-3.0-or-later
find_package(nlohmann_json 3.11 REQUIRED)
exofit_test(io
  SOURCES
    device_json_test.cpp
    params_json_test.cpp
    truth_json_test.cpp
  DEPS exofit::io nlohmann_json::nlohmann_json)
