# Unit tests of the deal.II-free model (GoogleTest).
find_package(GTest REQUIRED)
file(GLOB CLBC_MODEL_TESTS CONFIGURE_DEPENDS model/*.cc)
add_executable(clbc_model_tests ${CLBC_MODEL_TESTS})
target_link_libraries(clbc_model_tests clbc_model GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(clbc_model_tests TEST_PREFIX "model." DISCOVERY_TIMEOUT 60)
