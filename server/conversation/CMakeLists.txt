add_library(hyselam_conversation STATIC
  answers.cc
  conversation.cc
  dialogue.cc
  statements.cc
)
target_link_libraries(hyselam_conversation PUBLIC
  hyselam_map hyselam_language hyselam_merge hyselam_objects hyselam_gr2to hyselam_storage
  absl::strings absl::str_format)

hyselam_test(conversation_test
  SOURCES conversation_test.cc
  LIBS hyselam_conversation)
