yardstick_add_test(eval_test
  SOURCES regression_check_test.cc score_test.cc
  LIBS yardstick::eval yardstick::core)
