# The lexicon is data: lexicon.txt is compiled into the library, and editing
# it reconfigures and rebuilds.
set(HYSELAM_LEXICON ${CMAKE_CURRENT_SOURCE_DIR}/lexicon.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HYSELAM_LEXICON})
file(READ ${HYSELAM_LEXICON} HYSELAM_LEXICON_TEXT)
configure_file(lexicon_text.cc.in ${CMAKE_CURRENT_BINARY_DIR}/lexicon_text.cc @ONLY)

add_library(hyselam_language STATIC
  chunker.cc
  lexicon.cc
  notation.cc
  parser.cc
  reader.cc
  tokenizer.cc
  ${CMAKE_CURRENT_BINARY_DIR}/lexicon_text.cc
)
target_link_libraries(hyselam_language PUBLIC
  hyselam_proto hyselam_common absl::strings absl::str_format absl::flat_hash_map)

hyselam_test(language_test
  SOURCES parser_test.cc
  LIBS hyselam_language)
