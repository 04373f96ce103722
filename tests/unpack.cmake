# Unpacks ARCHIVE into DEST once (a stamp file marks success). No archive: nothing to do, and the
# real-data tests skip themselves.
if(NOT EXISTS "${ARCHIVE}")
  message(STATUS "no ${ARCHIVE}; real-data tests will skip")
  return()
endif()
if(EXISTS "${DEST}/.unpacked")
  return()
endif()
file(REMOVE_RECURSE "${DEST}")
file(MAKE_DIRECTORY "${DEST}")
file(ARCHIVE_EXTRACT INPUT "${ARCHIVE}" DESTINATION "${DEST}")
file(TOUCH "${DEST}/.unpacked")
