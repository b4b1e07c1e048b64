# The learning layer. learning/nn/ uses only Eigen and the standard library;
# learning/rl/ adds common/ and the interfaces of learning/environments/, which runs
# environments over diagrams; learning/pendulum/ (the Pendulum-v1 validation) and
# learning/docking/ (the seed's task, its training runs) are the applications.
safedock_object_library(safedock_learning
  nn/dense_kernels.cc
  nn/dense.cc
  nn/mlp.cc
  nn/adam.cc
  nn/text_io.cc
  nn/diagonal_gaussian.cc
  rl/gae.cc
  rl/running_mean_std.cc
  rl/checkpoint.cc
  rl/ppo_loss.cc
  rl/ppo_update.cc
  rl/actor_critic.cc
  rl/rollout_collector.cc
  rl/rollout_bytes.cc
  rl/process_group.cc
  rl/sharded_rollout_collector.cc
  rl/ppo_trainer.cc
  environments/diagram_environment.cc
  environments/vector_environment.cc
  pendulum/pendulum_environment.cc
  pendulum/pendulum_training.cc
  docking/docking_environment.cc
  docking/learned_policy.cc
  docking/docking_training_config.cc
  docking/docking_training.cc
  docking/experiment_aggregation.cc
  docking/experiment_report.cc
  docking/seed_claims.cc
  docking/tube_claims.cc)

# The dense kernels, compiled once per instruction set (nn/dense_kernels.h). Each
# object gets its -march level and a private name for Eigen's namespace, so that
# nothing compiled for one set can be linked in place of another's code.
set(SAFEDOCK_KERNEL_OBJECTS)
function(safedock_kernel_object suffix name table)
  set(target safedock_kernels_${suffix})
  add_library(${target} OBJECT nn/dense_kernels_isa.cc)
  target_include_directories(${target} PRIVATE ${SAFEDOCK_BUILD_INCLUDE_DIR})
  target_link_libraries(${target} PRIVATE Eigen3::Eigen)
  target_compile_definitions(${target} PRIVATE Eigen=safedock_eigen_${suffix}
                             SAFEDOCK_KERNEL_TABLE=${table} SAFEDOCK_KERNEL_NAME=${name})
  target_compile_options(${target} PRIVATE -O3 -ffp-contract=off ${ARGN})
  set(SAFEDOCK_KERNEL_OBJECTS ${SAFEDOCK_KERNEL_OBJECTS} ${target} PARENT_SCOPE)
endfunction()

safedock_kernel_object(generic generic DenseKernelsGeneric)
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=x86-64-v3 SAFEDOCK_HAS_MARCH_V3)
check_cxx_compiler_flag(-march=x86-64-v4 SAFEDOCK_HAS_MARCH_V4)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND SAFEDOCK_HAS_MARCH_V3)
  safedock_kernel_object(x86_64_v3 x86-64-v3 DenseKernelsX86_64V3 -march=x86-64-v3 -mtune=generic)
  target_compile_definitions(safedock_learning PRIVATE SAFEDOCK_HAVE_KERNELS_X86_64_V3)
  if(SAFEDOCK_HAS_MARCH_V4)
    # GCC 12 raises false -W(maybe-)uninitialized warnings inside its own AVX-512
    # intrinsics as Eigen uses them (GCC bug 105593; the sanitizer build shows the
    # plain form).
    safedock_kernel_object(x86_64_v4 x86-64-v4 DenseKernelsX86_64V4 -march=x86-64-v4 -mtune=generic
                           $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized> -Wno-uninitialized -Wno-array-bounds)
    target_compile_definitions(safedock_learning PRIVATE SAFEDOCK_HAVE_KERNELS_X86_64_V4)
  endif()
endif()
set(SAFEDOCK_KERNEL_OBJECTS ${SAFEDOCK_KERNEL_OBJECTS} PARENT_SCOPE)
