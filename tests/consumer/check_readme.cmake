# The README's library example must be tests/consumer/main.cpp, word for word.
file(READ ${README} readme)
file(READ ${EXAMPLE} example)
string(FIND "${readme}" "${example}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "README.md does not contain tests/consumer/main.cpp verbatim; copy it in")
endif()
