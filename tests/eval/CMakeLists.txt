yardstick_add_test(eval_test
  SOURCES score_test.cc
  LIBS yardstick::eval yardstick::core)
