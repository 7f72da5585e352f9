triprtd_cc_test(NAME gait_test
  SRCS
    bezier_test.cc
    gait_optimizer_test.cc
    hzd_transcription_test.cc
  DEPS triprtd::gait)
# hzd_transcription_test exercises a private header of libs/gait.
target_include_directories(gait_test PRIVATE ${PROJECT_SOURCE_DIR}/tests
  ${PROJECT_SOURCE_DIR}/libs/gait/src)
