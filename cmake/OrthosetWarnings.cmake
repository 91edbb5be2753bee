# Warnings as errors for the project's own targets: call orthoset_warnings(target).
function(orthoset_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                         -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wnull-dereference
                         -Wimplicit-fallthrough -Werror)
endfunction()
