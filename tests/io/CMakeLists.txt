# SPDX-License-Identifier: GPL-3.0-or-later
find_package(nlohmann_json 3.11 REQUIRED)
exofit_test(io
  SOURCES
    mocap_c3d_test.cpp
    mocap_io_test.cpp
    mocap_trc_test.cpp
    mocap_vicon_csv_test.cpp
    truth_json_test.cpp
  DEPS exofit::io nlohmann_json::nlohmann_json)
