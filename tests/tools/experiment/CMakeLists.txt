triprtd_cc_test(NAME tools_experiment_report_test
  SRCS report_test.cc
  DEPS triprtd_experiment_report)
target_include_directories(tools_experiment_report_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/libs/experiment)
# report.html rendered by headless Chromium (tools/experiment/report_html.sh).
add_test(NAME tools.report_html
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_html_test.sh $<TARGET_FILE:triprtd_experiment_cli>
          ${PROJECT_BINARY_DIR}/tests/system/small_bundle
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.report_html PROPERTIES FIXTURES_REQUIRED system_bundle TIMEOUT 300
  LABELS "report")
