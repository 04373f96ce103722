# Warnings for our own targets (the library is header-only, so its warnings show in these).
function(s2m_set_warnings target)
  if(MSVC)
    target_compile_options(${target} PRIVATE /W4 /permissive-)
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                             -Wno-sign-conversion)
    if(S2M_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
  if(S2M_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${S2M_SANITIZE} -fno-omit-frame-pointer
                                             -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=${S2M_SANITIZE})
  endif()
endfunction()
option(S2M_WERROR "Treat warnings as errors in our own targets" OFF)
