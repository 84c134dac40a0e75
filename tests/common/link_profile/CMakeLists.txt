# Link profiles (common/link_profile, docs/link_model.md).
tp_gtest(tp_link_profile_tests SOURCES profile_test.cpp DEPS tp_link_profile tp_config LABELS unit)
