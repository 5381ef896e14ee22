# One interface target that every cramq target links for warnings and sanitizers.
add_library(cramq_warnings INTERFACE)
target_compile_options(cramq_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic>)
if(CRAMQ_WERROR)
  target_compile_options(cramq_warnings INTERFACE -Werror)
endif()
if(CRAMQ_SANITIZE)
  # Applied globally so that every object, test and tool is instrumented alike.
  add_compile_options(-fsanitize=${CRAMQ_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${CRAMQ_SANITIZE})
endif()
