# The environment of the tests of a sanitizer build (THERMODEM_SANITIZE; docs/reliability.md):
#   SANITIZER_REPORTS     folder every sanitizer report is written to (report.<pid>); the
#                         scripts (tools/sanitize.sh, tools/fuzz.sh) require it empty
#   SANITIZER_ENV         for every test (and so for the thermodem processes tests start)
#   SANITIZER_PYTHON_ENV  for the Python tests: Debian's python3 is not instrumented, so the
#                         ASan runtime is preloaded, and leak checking is off for that process
#                         (the interpreter does not free its own objects at exit)
# Exit codes: a report ends the process with 86 (ASan, LSan, UBSan) or 66 (TSan), never with
# the 1 or 2 of a failed run or bad input that a test may expect.
set(SANITIZER_REPORTS ${CMAKE_BINARY_DIR}/sanitizer-reports)
set(SANITIZER_ENV)
set(SANITIZER_PYTHON_ENV)
if(THERMODEM_SANITIZE)
  file(MAKE_DIRECTORY ${SANITIZER_REPORTS})
  set(supp ${CMAKE_CURRENT_LIST_DIR})
  if(THERMODEM_SANITIZE MATCHES "address")
    # Allocation stacks are unwound the fast way (by frame pointers): they stop inside Debian's
    # libraries, built without them, so lsan-suite.supp names the library (whole stacks,
    # fast_unwind_on_malloc=0, cost 25 times the run time in yaml-cpp's and Eigen's allocations;
    # the HDF5 fuzz targets take them, tests/fuzz/CMakeLists.txt).
    # allocator_may_return_null=1: an allocation of an impossible size fails as it does without
    # ASan (malloc gives NULL, new throws std::bad_alloc) instead of ending the process: HDF5
    # asks for the sizes a damaged file's header announces and handles the NULL. The fuzz
    # targets of thermodem's own decoders set it to 0 (tests/fuzz/CMakeLists.txt).
    set(asan "exitcode=86:log_path=${SANITIZER_REPORTS}/report:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_invalid_pointer_pairs=0:allocator_may_return_null=1")
    list(APPEND SANITIZER_ENV "ASAN_OPTIONS=${asan}" "LSAN_OPTIONS=suppressions=${supp}/lsan-suite.supp:print_suppressions=0")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-x86_64.so
                    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND SANITIZER_PYTHON_ENV "LD_PRELOAD=${asan_runtime}" "ASAN_OPTIONS=${asan}:detect_leaks=0")
  endif()
  if(THERMODEM_SANITIZE MATCHES "undefined")
    list(APPEND SANITIZER_ENV "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:exitcode=86:log_path=${SANITIZER_REPORTS}/report")
    list(APPEND SANITIZER_PYTHON_ENV "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:exitcode=86:log_path=${SANITIZER_REPORTS}/report")
  endif()
  if(THERMODEM_SANITIZE MATCHES "thread")
    # OpenMP under TSan: clang's libomp with Archer (its OMPT tool, libarcher.so, which tells
    # TSan the happens-before edges of parallel regions, barriers and reductions that the
    # uninstrumented runtime creates), and TSan ignoring the races inside that runtime itself.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libarcher.so
                    OUTPUT_VARIABLE archer OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT EXISTS "${archer}")
      get_filename_component(llvm_lib ${CMAKE_CXX_COMPILER} REALPATH)
      get_filename_component(llvm_lib ${llvm_lib} DIRECTORY)
      set(archer ${llvm_lib}/../lib/libarcher.so)
    endif()
    if(NOT EXISTS "${archer}")
      message(FATAL_ERROR "THERMODEM_SANITIZE=thread needs LLVM's OpenMP with Archer (libomp-14-dev: libarcher.so), not found")
    endif()
    list(APPEND SANITIZER_ENV
         "TSAN_OPTIONS=exitcode=66:log_path=${SANITIZER_REPORTS}/report:ignore_noninstrumented_modules=1:suppressions=${supp}/tsan.supp"
         "OMP_TOOL_LIBRARIES=${archer}" "ARCHER_OPTIONS=verbose=0")
  endif()
endif()
