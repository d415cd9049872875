# lineup_set_warnings(<target>): the project's warning set, applied to our own code only
# (never to generated fastddsgen sources, which do not compile cleanly under -Wshadow).
function(lineup_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wno-missing-field-initializers)
endfunction()
