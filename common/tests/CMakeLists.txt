usar_gtest(common_yaml_test SOURCES yaml_reader_test.cpp LINK usar_yaml)
usar_gtest(common_profile_test SOURCES profile_test.cpp LINK usar_profile)
usar_gtest(common_core_test SOURCES core_test.cpp LINK usar_common_core)
usar_gtest(common_dds_test SOURCES dds_test.cpp key_filter_test.cpp LINK usar_dds DDS)
