find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2's main is compiled once and linked into every test program.
add_library(ltldiff_catch_main OBJECT catch_main.cpp)
target_link_libraries(ltldiff_catch_main PUBLIC Catch2::Catch2)
# The tests' standard: Catch2 compiles its string_view support only from C++17 on.
target_compile_features(ltldiff_catch_main PUBLIC cxx_std_20)

# ltldiff_add_tests(<name> <component> [GROUP] <sources>... [GROUP <sources>...]...): one test
# program per module, linked to its component alone, so a header that reaches past the
# component's dependencies (ltlf including Eigen, say) fails to build here. Each GROUP of sources
# is one translation unit (cmake/ltldiff_groups.cmake): a module's heavy headers are compiled a
# few times, not once per test file. Test cases tagged [long] (end-to-end runs) get the label
# "long", which the sanitizer preset leaves out.
function(ltldiff_add_tests name component)
  add_executable(${name})
  ltldiff_add_groups(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ltldiff::${component} ltldiff_catch_main ltldiff_test_data
                        ltldiff_strict)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  catch_discover_tests(${name} TEST_PREFIX "${name}: " TEST_SPEC "~[long]")
  catch_discover_tests(${name} TEST_PREFIX "${name}: " TEST_SPEC "[long]"
                       PROPERTIES LABELS long)
endfunction()

ltldiff_add_tests(ltlf_tests ltlf
  GROUP ltlf/instantiations.cpp ltlf/op.cpp ltlf/formula.cpp ltlf/parse.cpp ltlf/print.cpp
        ltlf/trace.cpp ltlf/read_trace.cpp ltlf/program.cpp ltlf/naive.cpp ltlf/evaluate.cpp
        ltlf/paper_formulas.cpp ltlf/rewrite.cpp ltlf/embedding.cpp
  GROUP ltlf/robustness.cpp ltlf/dfa.cpp ltlf/dfa_construction.cpp ltlf/monitor.cpp
        ltlf/transform.cpp)

ltldiff_add_tests(spec_tests spec spec/spec.cpp ltlf/lint.cpp spec/extract.cpp spec/generate.cpp
                  spec/replay_model.cpp)
if(TARGET ltldiff::http)
  ltldiff_add_tests(spec_http_tests http spec/chat_model.cpp)
endif()

ltldiff_add_tests(nn_tests nn
  GROUP nn/instantiations.cpp nn/activation.cpp nn/mlp.cpp nn/optimizer.cpp nn/time_embedding.cpp
        nn/random.cpp nn/safetensors.cpp nn/mlp_io.cpp
  GROUP nn/training.cpp nn/bf16.cpp nn/gemm.cpp)
# The bfloat16 and float weight kernels are chosen by the compiler's target flags: test the ones
# this machine's -march=native selects (AVX512-BF16, AVX-512 or AVX2) beside the portable ones.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  ltldiff_add_tests(nn_native_tests nn nn/bf16.cpp nn/gemm.cpp)
  # GCC 12's own AVX-512 intrinsics (_mm512_undefined_*) trip -W(maybe-)uninitialized.
  target_compile_options(nn_native_tests PRIVATE -march=native
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-uninitialized>)
endif()
# On an AVX-512 machine -march=native never selects the AVX2 weight kernel: test it on its own
# where this machine can run it.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-mavx2 -mfma")
  check_cxx_source_runs([[
int main() { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? 0 : 1; }
]] LTLDIFF_HOST_RUNS_AVX2)
  unset(CMAKE_REQUIRED_FLAGS)
  if(LTLDIFF_HOST_RUNS_AVX2)
    ltldiff_add_tests(nn_avx2_tests nn nn/gemm.cpp)
    target_compile_options(nn_avx2_tests PRIVATE -mavx2 -mfma -mno-avx512f
                           $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-uninitialized>)
  endif()
endif()
ltldiff_add_tests(trajectory_tests trajectory trajectory/instantiations.cpp
                  trajectory/predicates.cpp)
ltldiff_add_tests(diffusion_tests diffusion
  GROUP diffusion/instantiations.cpp diffusion/schedule.cpp diffusion/reverse_plan.cpp
        diffusion/network.cpp diffusion/satisfaction.cpp diffusion/regressor.cpp diffusion/io.cpp
  GROUP diffusion/denoiser.cpp diffusion/ltlmag.cpp diffusion/training.cpp)
# The arm world: kinematics and geometry; the world, its margins and scripts; the eleven tasks,
# the demonstration generators and the datasets.
ltldiff_add_tests(arm_tests arm
  GROUP arm/instantiations.cpp arm/frame.cpp arm/chain.cpp arm/kinematics.cpp arm/panda.cpp
        arm/ik.cpp arm/shape.cpp
  GROUP arm/collision.cpp arm/world.cpp arm/svg.cpp arm/margin.cpp arm/script.cpp
  GROUP arm/tasks.cpp arm/demo.cpp arm/dataset.cpp)

if(TARGET ltldiff::experiment)
  # Policies and the experiments on them; the cells end to end are [long].
  ltldiff_add_tests(policy_tests experiment
    GROUP policy/policy.cpp policy/guidance.cpp experiment/results.cpp experiment/cell.cpp)
endif()

add_subdirectory(cli)

# The package seen from outside: a consumer project built against an installed copy
# (find_package) and against the source tree (add_subdirectory); see consumer/CMakeLists.txt.
function(ltldiff_consumer_test mode uses)
  set(name consumer_${mode}_${uses})
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DUSES=${uses}
    -DLTLDIFF_BUILD=${PROJECT_BINARY_DIR} -DLTLDIFF_SOURCE=${PROJECT_SOURCE_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name} -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  set_tests_properties(${name} PROPERTIES LABELS consumer)
endfunction()
if(LTLDIFF_INSTALL)
  foreach(uses ltlf learning all)
    ltldiff_consumer_test(find_package ${uses})
  endforeach()
endif()
foreach(uses ltlf learning all)
  ltldiff_consumer_test(add_subdirectory ${uses})
endforeach()
