# The instruction sets compiled beside the x86-64 baseline, each SIMD width one translation unit
# with its own flags (docs/design.md, rule 4), chosen at run time (ensemble/engine.cpp). The flags
# are written here once, for every family of per-ISA files (ensemble/runner_*, bench/kernel_*,
# bench/fma_*, tests/kernels/lane_avx512.cpp).
set(PODIA_ISA_FLAGS_avx2 -mavx2 -mfma)
# (-Wno-uninitialized: GCC 12 warns inside its own avx512fintrin.h, about the _mm512_undefined_* xsimd uses.)
set(PODIA_ISA_FLAGS_avx512 -mavx2 -mfma -mavx512f -mavx512cd -mavx512bw -mavx512dq -mavx512vl -Wno-uninitialized)

# podia_isa_file(TARGET FILE ISA [OPTION...]): FILE joins TARGET, compiled with ISA's flags (then
# the OPTIONs). Call it from the folder that holds FILE (source properties are per folder).
function(podia_isa_file target file isa)
  target_sources(${target} PRIVATE ${file})
  set(options ${PODIA_ISA_FLAGS_${isa}} ${ARGN})
  set_source_files_properties(${file} PROPERTIES COMPILE_OPTIONS "${options}")
endfunction()

# podia_isa_family(TARGET PREFIX [OPTION...]): PREFIX_avx2.cpp and PREFIX_avx512.cpp, each with
# its flags, on x86-64 (elsewhere nothing: the family's baseline files stand alone).
function(podia_isa_family target prefix)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    foreach(isa avx2 avx512)
      podia_isa_file(${target} ${prefix}_${isa}.cpp ${isa} ${ARGN})
    endforeach()
  endif()
endfunction()
