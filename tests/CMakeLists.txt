if(NOT HYSELAM_TESTS)
  return()
endif()

add_subdirectory(testing)

hyselam_test(sqlite_store_test
  SOURCES sqlite_store_test.cc store_suite.cc
  LIBS hyselam_storage hyselam_testing)
