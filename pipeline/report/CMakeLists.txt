# SPDX-License-Identifier: GPL-3.0-or-later
# The report's 3D viewer: three.js from the npm registry (versions locked in package-lock.json),
# bundled with src/viewer.js by esbuild and compiled into the exofit binary with the style sheet.
# Everything happens in the build folder; the source tree gets no node_modules.
find_program(NPM_PROGRAM npm REQUIRED)
find_program(NODE_PROGRAM node REQUIRED)
set(work ${CMAKE_CURRENT_BINARY_DIR})
set(stamp ${work}/node_modules/.exofit-npm-ci.stamp)
add_custom_command(
  OUTPUT ${stamp}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${work}/
  COMMAND ${NPM_PROGRAM} ci --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
  WORKING_DIRECTORY ${work}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci: three.js, esbuild, playwright-core (report viewer)"
  VERBATIM)
add_custom_command(
  OUTPUT ${work}/viewer.bundle.js
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer.js ${work}/viewer.js
  COMMAND ${work}/node_modules/.bin/esbuild ${work}/viewer.js --bundle --minify --format=iife
          --target=es2020 --charset=ascii --legal-comments=none --log-level=warning
          --outfile=${work}/viewer.bundle.js
  WORKING_DIRECTORY ${work}
  DEPENDS ${stamp} ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer.js
  COMMENT "esbuild: report viewer bundle"
  VERBATIM)
add_custom_command(
  OUTPUT ${work}/report_assets.cpp
  COMMAND ${NODE_PROGRAM} ${CMAKE_CURRENT_SOURCE_DIR}/tools/embed.mjs ${work}/report_assets.cpp
          kViewerJs=${work}/viewer.bundle.js kReportCss=${CMAKE_CURRENT_SOURCE_DIR}/src/report.css
  DEPENDS ${work}/viewer.bundle.js ${CMAKE_CURRENT_SOURCE_DIR}/src/report.css
          ${CMAKE_CURRENT_SOURCE_DIR}/tools/embed.mjs
  COMMENT "Embedding the report viewer and style sheet"
  VERBATIM)
set(EXOFIT_REPORT_ASSETS_CPP ${work}/report_assets.cpp PARENT_SCOPE)
set(EXOFIT_REPORT_NODE_MODULES ${work}/node_modules CACHE INTERNAL "node_modules of the report viewer build")
add_custom_target(exofit_report_assets DEPENDS ${work}/report_assets.cpp)
