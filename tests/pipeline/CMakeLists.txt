# SPDX-License-Identifier: GPL-3.0-or-later
find_package(nlohmann_json 3.11 REQUIRED)
exofit_test(pipeline
  SOURCES
    cli_check_test.cpp
    cli_inspect_test.cpp
    cli_workspace_test.cpp
    cli_kinematics_test.cpp
    cmd_mannequin_test.cpp
    samples_test.cpp
    part_design_test.cpp
    simulate_scan_cli_test.cpp
    cmd_subject_test.cpp
    report_html_test.cpp
    stage_cache_test.cpp
    skin_cache_test.cpp
    body_frame_memo_test.cpp
    ../support/cli_runner.cpp
    ../support/makehuman_test_data.cpp
    ../support/synthetic_subject.cpp
    ../support/test_files.cpp
    ../support/test_meshes.cpp
  DEPS exofit::pipeline exofit::io exofit::kinematics exofit::mannequin exofit::cadgen
       exofit::landmarks nlohmann_json::nlohmann_json)
# skin_cache_test reads the pipeline's internal skin cache header.
target_include_directories(exofit_pipeline_tests PRIVATE ${PROJECT_SOURCE_DIR}/pipeline/src)
# The tests run the built CLI, so it must exist before they do.
add_dependencies(exofit_pipeline_tests exofit)

# The report in a real browser (Debian's chromium, headless, driven by playwright-core): a
# synthetic report from the writer here; the design tests drive the report of a real sample.
set(report_artefacts ${PROJECT_BINARY_DIR}/test-artefacts)
file(MAKE_DIRECTORY ${report_artefacts})
add_test(NAME ReportBrowser.SyntheticReport
         COMMAND sh -c "EXOFIT_REPORT_FIXTURE='${report_artefacts}/synthetic_report.html' \
$<TARGET_FILE:exofit_pipeline_tests> --gtest_filter=ReportHtml.WritesTheBrowserTestFixture \
&& node '${PROJECT_SOURCE_DIR}/tests/browser/report_browser_test.mjs' \
'${report_artefacts}/synthetic_report.html' '${report_artefacts}/synthetic_report.png'")
set_tests_properties(ReportBrowser.SyntheticReport PROPERTIES
  LABELS browser
  ENVIRONMENT "EXOFIT_NODE_MODULES=${EXOFIT_REPORT_NODE_MODULES}"
  TIMEOUT 180)
add_test(NAME ReportBrowser.SampleDesign
         COMMAND sh -c "$<TARGET_FILE:exofit> design '${PROJECT_SOURCE_DIR}/samples/subject_a.ply' \
--out '${report_artefacts}/design_subject_a' --quiet --poses 20000 --skip-parts; \
test -f '${report_artefacts}/design_subject_a/report.html' && node '${PROJECT_SOURCE_DIR}/tests/browser/report_browser_test.mjs' \
'${report_artefacts}/design_subject_a/report.html' '${report_artefacts}/design_subject_a.png'")
set_tests_properties(ReportBrowser.SampleDesign PROPERTIES
  LABELS "browser;slow"
  COST 60
  ENVIRONMENT "EXOFIT_NODE_MODULES=${EXOFIT_REPORT_NODE_MODULES}"
  TIMEOUT 900)

# exofit design and batch end to end on the committed samples: every stage runs (minutes).
exofit_test(design
  SOURCES
    design_cli_test.cpp
    ../support/cli_runner.cpp
    ../support/test_files.cpp
  DEPS exofit::io nlohmann_json::nlohmann_json
  LABELS slow)
if(TARGET exofit_design_tests)
  add_dependencies(exofit_design_tests exofit)
endif()
# scripts/make-samples.sh remakes samples/ (three mannequins and their simulated scans): minutes.
exofit_test(samples
  SOURCES
    samples_regeneration_test.cpp
    ../support/test_files.cpp
  DEPS exofit::io nlohmann_json::nlohmann_json
  LABELS slow)
if(TARGET exofit_samples_tests)
  add_dependencies(exofit_samples_tests exofit)
endif()
