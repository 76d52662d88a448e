# flythrough_warnings: an INTERFACE target every project target links PRIVATE.
# Floating point stays IEEE-exact: no fast-math style flags, no FMA contraction (bit-identical frames
# must not depend on where the compiler chose to fuse a multiply-add).
add_library(flythrough_warnings INTERFACE)
target_compile_options(flythrough_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion-null -Wnon-virtual-dtor
  -ffp-contract=off)
if(FLYTHROUGH_WERROR)
  target_compile_options(flythrough_warnings INTERFACE -Werror)
endif()
if(FLYTHROUGH_SANITIZE)
  # Every UBSan finding stops the program (a report that scrolls by is no test).
  target_compile_options(flythrough_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(flythrough_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(FLYTHROUGH_FUZZ)
  target_compile_options(flythrough_warnings INTERFACE -fsanitize=fuzzer-no-link)  # coverage for libFuzzer
endif()
