/* threefold's portability header: the one place where the kernels' dialect (OpenCL C 1.2 plus
 * Intel channels and host pipes) is mapped onto each build. Kernels use only these names:
 *
 *   CHANNEL(T, name, depth)        program scope: a channel of T with a declared depth
 *   READ_CHANNEL(name)             blocking read, returns T
 *   WRITE_CHANNEL(name, value)     blocking write
 *   CHANNEL_ACCESS                 first parameter of every kernel and helper that uses a
 *                                  channel (no comma after it)
 *   WITH_CHANNELS                  first argument when calling such a helper (no comma)
 *   HOST_PIPE_IN(T, name)          kernel parameter: a host-to-device pipe of T
 *   HOST_PIPE_OUT(T, name)         kernel parameter: a device-to-host pipe of T
 *   READ_HOST_PIPE(name, ptr)      blocking read into *ptr, 0 on success (as read_pipe)
 *   WRITE_HOST_PIPE(name, ptr)     blocking write of *ptr, 0 on success (as write_pipe)
 *   PASS_HOST_PIPE(name)           a host pipe as the argument of a helper function
 *   PERSISTENT_ARRAY(T, name, n)   program scope } an on-chip memory kept between invocations:
 *   KERNEL_MEMORY(T, name, n)      kernel body   } write both; each build expands one of them
 *   STATE_PTR                      address space of pointers to that memory
 *   UNROLL(n)                      #pragma unroll n
 *   MAKE_INT4(a, b, c, d)          an int4 value
 *
 * Builds: THREEFOLD_TARGET_INTEL (aoc; also chosen by the SDK's own defines), THREEFOLD_TARGET_POCL
 * (any OpenCL 2.0 runtime without channels or pipes: ring buffers in global memory),
 * THREEFOLD_TARGET_GOLDEN (g++; include hls/golden_runtime.hpp first), THREEFOLD_TARGET_MODEL
 * (clang to LLVM IR for the cycle model: channel operations become runtime calls). */
#ifndef THREEFOLD_HLS_H
#define THREEFOLD_HLS_H

#if !defined(THREEFOLD_TARGET_INTEL) && !defined(THREEFOLD_TARGET_POCL) && \
    !defined(THREEFOLD_TARGET_GOLDEN) && !defined(THREEFOLD_TARGET_MODEL)
#if defined(INTELFPGA_CL) || defined(__INTELFPGA_COMPILER__) || defined(ALTERA_CL)
#define THREEFOLD_TARGET_INTEL 1
#elif defined(__cplusplus)
#define THREEFOLD_TARGET_GOLDEN 1
#else
#define THREEFOLD_TARGET_POCL 1
#endif
#endif

#define TF_PRAGMA(x) _Pragma(#x)

/* ---------------------------------------------------------------- Intel FPGA SDK for OpenCL */
#if defined(THREEFOLD_TARGET_INTEL)
#pragma OPENCL EXTENSION cl_intel_channels : enable
#define CHANNEL(T, name, N) channel T name __attribute__((depth(N)))
#define CHANNEL_ACCESS
#define WITH_CHANNELS
#define READ_CHANNEL(name) read_channel_intel(name)
#define WRITE_CHANNEL(name, value) write_channel_intel(name, value)
#define HOST_PIPE_IN(T, name) __attribute__((intel_host_accessible, blocking)) __read_only pipe T name
#define HOST_PIPE_OUT(T, name) __attribute__((intel_host_accessible, blocking)) __write_only pipe T name
#define READ_HOST_PIPE(name, ptr) read_pipe(name, ptr)
#define WRITE_HOST_PIPE(name, ptr) write_pipe(name, ptr)
#define PASS_HOST_PIPE(name) name
/* aoc has no program-scope arrays; a private array of a single-work-item kernel becomes an
 * on-chip memory that keeps its contents between invocations (the seed relies on this). */
#define PERSISTENT_ARRAY(T, name, n)
#define KERNEL_MEMORY(T, name, n) T name[n]
#define STATE_PTR
#define UNROLL(n) TF_PRAGMA(unroll n)
#define MAKE_INT4(a, b, c, d) ((int4)((a), (b), (c), (d)))

/* ---------------------------------------------------------------- PoCL and other OpenCL 2.0 */
#elif defined(THREEFOLD_TARGET_POCL)
/* Channels and host pipes become single-producer single-consumer rings in global memory. PoCL
 * gives every kernel its own copy of program-scope variables, so a channel cannot live there:
 * all channels of a program share one buffer that the host passes as the first argument of
 * each kernel that uses them (CHANNEL_ACCESS), channel k at region k (CHANNEL numbers them in
 * declaration order). A region is ctl[4] (reads, writes) then the int4 slots. Connected kernels
 * must run concurrently (one PoCL worker thread each); with TF_RING_SLOTS defined the host runs
 * them one after the other and every ring holds a whole invocation (the sequential fallback). */
#ifdef TF_RING_SLOTS
#define TF_CHANNEL_SLOTS(N) (TF_RING_SLOTS)
#define TF_REGION_SLOTS (TF_RING_SLOTS)
#else
#define TF_CHANNEL_SLOTS(N) (N)
#ifndef TF_REGION_SLOTS
#define TF_REGION_SLOTS 1024
#endif
#endif
#define TF_REGION_INTS (4 + 4 * TF_REGION_SLOTS)
int4 tf_ring_read(volatile __global int* ctl, __global int4* slots, int capacity) {
  const int reads = ctl[0];
  while (atomic_add(&ctl[1], 0) == reads) {
  }
  mem_fence(CLK_GLOBAL_MEM_FENCE);
  const int4 value = slots[reads % capacity];
  mem_fence(CLK_GLOBAL_MEM_FENCE);
  atomic_xchg(&ctl[0], reads + 1);
  return value;
}
void tf_ring_write(volatile __global int* ctl, __global int4* slots, int capacity, int4 value) {
  const int writes = ctl[1];
  while (writes - atomic_add(&ctl[0], 0) >= capacity) {
  }
  mem_fence(CLK_GLOBAL_MEM_FENCE);
  slots[writes % capacity] = value;
  mem_fence(CLK_GLOBAL_MEM_FENCE);
  atomic_xchg(&ctl[1], writes + 1);
}
#define TF_REGION(index) (tf_channels + (index) * TF_REGION_INTS)
#define CHANNEL(T, name, N)                                                  \
  typedef char name##_depth_fits_region[(N) <= TF_REGION_SLOTS ? 1 : -1];    \
  __constant int name##_region = __COUNTER__;                                \
  __constant int name##_capacity = TF_CHANNEL_SLOTS(N)
#define CHANNEL_ACCESS volatile __global int* tf_channels,
#define WITH_CHANNELS tf_channels,
#define READ_CHANNEL(name)                                                                  \
  tf_ring_read(TF_REGION(name##_region), (__global int4*)(TF_REGION(name##_region) + 4), \
               name##_capacity)
#define WRITE_CHANNEL(name, value)                                                          \
  tf_ring_write(TF_REGION(name##_region), (__global int4*)(TF_REGION(name##_region) + 4), \
                name##_capacity, value)
#define HOST_PIPE_IN(T, name) \
  __global T* name##_slots, volatile __global int* name##_ctl, int name##_capacity
#define HOST_PIPE_OUT(T, name) HOST_PIPE_IN(T, name)
#define READ_HOST_PIPE(name, ptr) \
  ((*(ptr) = tf_ring_read(name##_ctl, name##_slots, name##_capacity)), 0)
#define WRITE_HOST_PIPE(name, ptr) \
  (tf_ring_write(name##_ctl, name##_slots, name##_capacity, *(ptr)), 0)
#define PASS_HOST_PIPE(name) name##_slots, name##_ctl, name##_capacity
#define PERSISTENT_ARRAY(T, name, n) __global T name[n]
#define KERNEL_MEMORY(T, name, n)
#define STATE_PTR __global
#define UNROLL(n) TF_PRAGMA(unroll n)
#define MAKE_INT4(a, b, c, d) ((int4)((a), (b), (c), (d)))

/* ---------------------------------------------------------------- clang to IR (cycle model) */
#elif defined(THREEFOLD_TARGET_MODEL)
/* A channel is a program-scope descriptor holding its depth; the model's runtime implements the
 * calls as bounded FIFOs and sees which kernel and source line each call comes from. */
typedef struct {
  int depth;
} tf_channel;
int4 tf_model_channel_read(__global tf_channel* channel);
void tf_model_channel_write(__global tf_channel* channel, int4 value);
#define CHANNEL(T, name, N) __global tf_channel name = {N}
#define CHANNEL_ACCESS
#define WITH_CHANNELS
#define READ_CHANNEL(name) tf_model_channel_read(&name)
#define WRITE_CHANNEL(name, value) tf_model_channel_write(&name, value)
#define HOST_PIPE_IN(T, name) __global tf_channel* name
#define HOST_PIPE_OUT(T, name) __global tf_channel* name
#define READ_HOST_PIPE(name, ptr) ((*(ptr) = tf_model_channel_read(name)), 0)
#define WRITE_HOST_PIPE(name, ptr) (tf_model_channel_write(name, *(ptr)), 0)
#define PASS_HOST_PIPE(name) name
#define PERSISTENT_ARRAY(T, name, n) __global T name[n]
#define KERNEL_MEMORY(T, name, n)
#define STATE_PTR __global
#define UNROLL(n) TF_PRAGMA(unroll n)
#define MAKE_INT4(a, b, c, d) ((int4)((a), (b), (c), (d)))

/* ---------------------------------------------------------------- g++ (golden) */
#elif defined(THREEFOLD_TARGET_GOLDEN)
#ifndef THREEFOLD_GOLDEN_RUNTIME_HPP
#error "the golden build includes hls/golden_runtime.hpp before the kernel"
#endif
#define __kernel
#define __global
#define __local
#define __constant const
#define restrict __restrict
typedef ::threefold::golden::int4 int4;
#define CHANNEL(T, name, N) static ::threefold::golden::Channel<T> name(#name, N, true)
#define CHANNEL_ACCESS
#define WITH_CHANNELS
#define READ_CHANNEL(name) name.read()
#define WRITE_CHANNEL(name, value) name.write(value)
#define HOST_PIPE_IN(T, name) ::threefold::golden::Channel<T>& name
#define HOST_PIPE_OUT(T, name) ::threefold::golden::Channel<T>& name
#define READ_HOST_PIPE(name, ptr) name.read_into(ptr)
#define WRITE_HOST_PIPE(name, ptr) name.write_from(ptr)
#define PASS_HOST_PIPE(name) name
#define PERSISTENT_ARRAY(T, name, n) static T name[n]
#define KERNEL_MEMORY(T, name, n)
#define STATE_PTR
/* The unroll pragma is a hardware directive; on a CPU g++'s own vectoriser does far better than
 * `#pragma GCC unroll` (5x on the deadline scan), so the golden build leaves it out. */
#define UNROLL(n)
#define MAKE_INT4(a, b, c, d) (int4{(a), (b), (c), (d)})
#endif

#endif
