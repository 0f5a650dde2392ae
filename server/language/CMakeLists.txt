# The lexicon is data: lexicon.txt is compiled into the library, and editing
# it reconfigures and rebuilds.
set(HYSELAM_LEXICON ${CMAKE_CURRENT_SOURCE_DIR}/lexicon.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HYSELAM_LEXICON})
file(READ ${HYSELAM_LEXICON} HYSELAM_LEXICON_TEXT)
configure_file(lexicon_text.cc.in ${CMAKE_CURRENT_BINARY_DIR}/lexicon_text.cc @ONLY)

# What WordNet's senses of a word are (a place, a thing, a person...), for
# the name likelihood: generated at build time from Debian's wordnet-base.
set(HYSELAM_WORDNET_DIR /usr/share/wordnet CACHE PATH "WordNet 3.0 dictionary files")
if(NOT EXISTS ${HYSELAM_WORDNET_DIR}/data.noun)
  message(FATAL_ERROR "WordNet not found in ${HYSELAM_WORDNET_DIR}: run tools/install-deps.sh "
                      "(Debian package wordnet-base)")
endif()
add_executable(word_senses_gen word_senses_gen.cc)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/word_senses.cc
  COMMAND word_senses_gen ${HYSELAM_WORDNET_DIR} ${CMAKE_CURRENT_BINARY_DIR}/word_senses.cc
  DEPENDS word_senses_gen ${HYSELAM_WORDNET_DIR}/data.noun
  COMMENT "Reading WordNet's word senses")

add_library(hyselam_language STATIC
  chunker.cc
  lexicon.cc
  name_likelihood.cc
  notation.cc
  parser.cc
  reader.cc
  tokenizer.cc
  ${CMAKE_CURRENT_BINARY_DIR}/lexicon_text.cc
  ${CMAKE_CURRENT_BINARY_DIR}/word_senses.cc
)
target_link_libraries(hyselam_language PUBLIC
  hyselam_proto hyselam_common absl::strings absl::str_format absl::flat_hash_map)

hyselam_test(language_test
  SOURCES parser_test.cc name_likelihood_test.cc
  LIBS hyselam_language)
