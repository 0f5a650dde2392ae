add_library(hyselam_language STATIC
  parser.cc
  tokenizer.cc
)
target_link_libraries(hyselam_language PUBLIC
  hyselam_proto hyselam_common absl::strings absl::str_format)

hyselam_test(language_test
  SOURCES parser_test.cc
  LIBS hyselam_language)
