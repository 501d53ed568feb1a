/* The Intel FPGA SDK's dialect on PoCL (host/pocl/sdk_pocl_backend.hpp): OpenCL C 2.0 included
 * before the user's unmodified kernel file; a generated epilogue (sdk_pocl_source.cpp) follows
 * it. PoCL has no pipes (clCreatePipe fails) and rejects Intel channels, so both become rings in
 * one shared-virtual-memory allocation the host owns (sdk_pocl_rings.hpp mirrors the layout):
 *
 *   control block (64 bytes) | ring headers (64 bytes each) | ring slots
 *
 * A ring is a locked multi-producer multi-consumer queue of fixed-size values: the lock (an
 * atomic exchange, acquire/release at device scope) orders the payload bytes before the index
 * that publishes them. Blocking operations spin, non-blocking ones try once. Every operation
 * checks the control block's stop flag: once the host sets it (the run ended, or timed out), a
 * read returns zeros and a write is dropped without touching the ring, so spinning kernels
 * return and the rings keep what they held. A waiting operation counts itself in its ring's
 * blocked_reads / blocked_writes and leaves its source line, which the host reads for deadlock
 * and timeout reports. */
#define INTELFPGA_CL 1

/* Channels: a program-scope __global variable of the payload type (an array of channels is an
 * array); its address is the channel's identity, which the epilogue's __tf_channel_index maps
 * to a ring. The variables themselves are never read or written. */
#define channel __global

/* Host pipes: `__read_only pipe T p` becomes a by-value parameter `const T p` whose first bytes
 * (little-endian, up to 4) carry the ring's index, set by the host. The access qualifiers go:
 * on a non-pipe, non-image parameter clang refuses them (images are not in the SDK's dialect). */
#define pipe const
#define __read_only
#define __write_only
#define read_only
#define write_only

typedef struct {
  atomic_int stop;        /* set by the host: every operation returns at once */
  atomic_int error;       /* 0, or one of TF_ERROR_* (the first wins) */
  atomic_int error_line;  /* __LINE__ of the failing operation */
  atomic_int error_value; /* the ring index, or the payload size given */
  uint rings;
  uint reserved[11];
} __tf_control;

typedef struct {
  atomic_int lock;
  atomic_uint head;           /* values read so far */
  atomic_uint tail;           /* values written so far */
  atomic_int blocked_reads;   /* operations waiting for a value */
  atomic_int blocked_writes;  /* operations waiting for room */
  atomic_int read_line;       /* __LINE__ of the newest waiting read */
  atomic_int write_line;      /* __LINE__ of the newest waiting write */
  atomic_uint max_fill;
  uint capacity;              /* values; a power of two */
  uint value_bytes;
  ulong data;                 /* byte offset of the slots from the allocation's start */
  uint reserved[4];
} __tf_ring;

/* OpenCL 2.0's atomic_load_explicit & co. as clang's builtins for them: PoCL 3.1's kernel
 * header declares the C11-style atomics only for its own OpenCL C version, 1.2. Same semantics:
 * an order and a scope, device scope here. */
#define __TF_LOAD(p, order) __opencl_atomic_load((p), (order), __OPENCL_MEMORY_SCOPE_DEVICE)
#define __TF_STORE(p, v, order) \
  __opencl_atomic_store((p), (v), (order), __OPENCL_MEMORY_SCOPE_DEVICE)
#define __TF_EXCHANGE(p, v, order) \
  __opencl_atomic_exchange((p), (v), (order), __OPENCL_MEMORY_SCOPE_DEVICE)
#define __TF_ADD(p, v) \
  __opencl_atomic_fetch_add((p), (v), __ATOMIC_SEQ_CST, __OPENCL_MEMORY_SCOPE_DEVICE)
#define __TF_SUB(p, v) \
  __opencl_atomic_fetch_sub((p), (v), __ATOMIC_SEQ_CST, __OPENCL_MEMORY_SCOPE_DEVICE)

#define TF_ERROR_UNKNOWN_RING 1 /* a channel address or pipe index the epilogue does not know */
#define TF_ERROR_VALUE_SIZE 2   /* a value whose size is not the ring's */

/* The shared allocation: each of the epilogue's wrapper kernels sets its own copy (PoCL gives
 * every kernel its own program-scope variables) before it calls the user's kernel. */
__global uchar* __tf_state;

int __tf_channel_index(const __global void* address); /* defined by the epilogue */

__global __tf_control* __tf_control_block(void) { return (__global __tf_control*)__tf_state; }

bool __tf_stopped(void) {
  return __TF_LOAD(&__tf_control_block()->stop, __ATOMIC_ACQUIRE) != 0;
}

void __tf_fail(int code, int line, int value) {
  __global __tf_control* control = __tf_control_block();
  int none = 0;
  if (__opencl_atomic_compare_exchange_strong(&control->error, &none, code, __ATOMIC_SEQ_CST,
                                              __ATOMIC_SEQ_CST, __OPENCL_MEMORY_SCOPE_DEVICE)) {
    __TF_STORE(&control->error_line, line, __ATOMIC_SEQ_CST);
    __TF_STORE(&control->error_value, value, __ATOMIC_SEQ_CST);
  }
  __TF_STORE(&control->stop, 1, __ATOMIC_SEQ_CST);
}

/* The ring, or 0 (after recording the error) when the index or the size is wrong. */
__global __tf_ring* __tf_ring_checked(int index, uint bytes, int line) {
  if (index < 0 || (uint)index >= __tf_control_block()->rings) {
    __tf_fail(TF_ERROR_UNKNOWN_RING, line, index);
    return 0;
  }
  __global __tf_ring* ring = (__global __tf_ring*)(__tf_state + sizeof(__tf_control)) + index;
  if (ring->value_bytes != bytes) {
    __tf_fail(TF_ERROR_VALUE_SIZE, line, (int)bytes);
    return 0;
  }
  return ring;
}

void __tf_lock(__global __tf_ring* ring) {
  while (__TF_EXCHANGE(&ring->lock, 1, __ATOMIC_ACQUIRE)) {
  }
}

void __tf_unlock(__global __tf_ring* ring) {
  __TF_STORE(&ring->lock, 0, __ATOMIC_RELEASE);
}

__global uchar* __tf_slot(__global __tf_ring* ring, uint position) {
  return __tf_state + ring->data + (ulong)(position & (ring->capacity - 1)) * ring->value_bytes;
}

/* One attempt under the ring's lock. `waiting`: this operation counted itself as blocked, which
 * it undoes before the index moves (so a counted operation has never completed). */
bool __tf_try_read(__global __tf_ring* ring, void* value, bool waiting) {
  __tf_lock(ring);
  const uint head = __TF_LOAD(&ring->head, __ATOMIC_RELAXED);
  const uint tail = __TF_LOAD(&ring->tail, __ATOMIC_RELAXED);
  const bool ready = tail != head;
  if (ready) {
    const __global uchar* slot = __tf_slot(ring, head);
    uchar* out = (uchar*)value;
    for (uint i = 0; i < ring->value_bytes; ++i) out[i] = slot[i];
    if (waiting) __TF_SUB(&ring->blocked_reads, 1);
    __TF_STORE(&ring->head, head + 1, __ATOMIC_SEQ_CST);
  }
  __tf_unlock(ring);
  return ready;
}

bool __tf_try_write(__global __tf_ring* ring, const void* value, bool waiting) {
  __tf_lock(ring);
  const uint head = __TF_LOAD(&ring->head, __ATOMIC_RELAXED);
  const uint tail = __TF_LOAD(&ring->tail, __ATOMIC_RELAXED);
  const bool room = tail - head < ring->capacity;
  if (room) {
    __global uchar* slot = __tf_slot(ring, tail);
    const uchar* in = (const uchar*)value;
    for (uint i = 0; i < ring->value_bytes; ++i) slot[i] = in[i];
    if (waiting) __TF_SUB(&ring->blocked_writes, 1);
    __TF_STORE(&ring->tail, tail + 1, __ATOMIC_SEQ_CST);
    const uint fill = tail + 1 - head;
    if (fill > __TF_LOAD(&ring->max_fill, __ATOMIC_RELAXED))
      __TF_STORE(&ring->max_fill, fill, __ATOMIC_RELAXED);
  }
  __tf_unlock(ring);
  return room;
}

void __tf_zero(void* value, uint bytes) {
  uchar* out = (uchar*)value;
  for (uint i = 0; i < bytes; ++i) out[i] = 0;
}

/* Whether an attempt could succeed, without the lock: waiting operations spin on this, so the
 * lock is only contended when something changed. */
bool __tf_readable(__global __tf_ring* ring) {
  return __TF_LOAD(&ring->tail, __ATOMIC_ACQUIRE) != __TF_LOAD(&ring->head, __ATOMIC_ACQUIRE);
}

bool __tf_writable(__global __tf_ring* ring) {
  return __TF_LOAD(&ring->tail, __ATOMIC_ACQUIRE) - __TF_LOAD(&ring->head, __ATOMIC_ACQUIRE) <
         ring->capacity;
}

void __tf_ring_read(int index, void* value, uint bytes, int line) {
  __global __tf_ring* ring = __tf_ring_checked(index, bytes, line);
  bool waiting = false;
  while (ring && !__tf_stopped()) {
    if (__tf_readable(ring) && __tf_try_read(ring, value, waiting)) return;
    if (!waiting) {
      waiting = true;
      __TF_STORE(&ring->read_line, line, __ATOMIC_SEQ_CST);
      __TF_ADD(&ring->blocked_reads, 1);
    }
  }
  if (waiting) __TF_SUB(&ring->blocked_reads, 1);
  __tf_zero(value, bytes);
}

bool __tf_ring_read_nb(int index, void* value, uint bytes, int line) {
  __global __tf_ring* ring = __tf_ring_checked(index, bytes, line);
  if (ring && !__tf_stopped() && __tf_try_read(ring, value, false)) return true;
  __tf_zero(value, bytes);
  return false;
}

void __tf_ring_write(int index, const void* value, uint bytes, int line) {
  __global __tf_ring* ring = __tf_ring_checked(index, bytes, line);
  bool waiting = false;
  while (ring && !__tf_stopped()) {
    if (__tf_writable(ring) && __tf_try_write(ring, value, waiting)) return;
    if (!waiting) {
      waiting = true;
      __TF_STORE(&ring->write_line, line, __ATOMIC_SEQ_CST);
      __TF_ADD(&ring->blocked_writes, 1);
    }
  }
  if (waiting) __TF_SUB(&ring->blocked_writes, 1);
}

bool __tf_ring_write_nb(int index, const void* value, uint bytes, int line) {
  __global __tf_ring* ring = __tf_ring_checked(index, bytes, line);
  return ring && !__tf_stopped() && __tf_try_write(ring, value, false);
}

/* A host pipe parameter's ring index, from the first bytes of its value. */
int __tf_pipe_index(const void* parameter, uint bytes) {
  const uchar* in = (const uchar*)parameter;
  int index = 0;
  for (uint i = 0; i < bytes && i < 4; ++i) index |= (int)in[i] << (8 * i);
  return index;
}

/* `(void)0, (ch)` drops the channel's address space from __typeof__, so the temporary is a
 * private variable, as in the front end's prelude (model/frontend/sdk_prelude.cpp). */
#define read_channel_intel(ch)                                                               \
  ({                                                                                         \
    __typeof__((void)0, (ch)) __tf_value;                                                    \
    __tf_ring_read(__tf_channel_index(&(ch)), &__tf_value, (uint)sizeof(__tf_value),         \
                   __LINE__);                                                                \
    __tf_value;                                                                              \
  })
#define read_channel_nb_intel(ch, valid)                                                     \
  ({                                                                                         \
    __typeof__((void)0, (ch)) __tf_value;                                                    \
    *(valid) = __tf_ring_read_nb(__tf_channel_index(&(ch)), &__tf_value,                     \
                                 (uint)sizeof(__tf_value), __LINE__);                        \
    __tf_value;                                                                              \
  })
#define write_channel_intel(ch, data)                                                        \
  ({                                                                                         \
    __typeof__((void)0, (ch)) __tf_value = (data);                                           \
    __tf_ring_write(__tf_channel_index(&(ch)), &__tf_value, (uint)sizeof(__tf_value),        \
                    __LINE__);                                                               \
  })
#define write_channel_nb_intel(ch, data)                                                     \
  ({                                                                                         \
    __typeof__((void)0, (ch)) __tf_value = (data);                                           \
    __tf_ring_write_nb(__tf_channel_index(&(ch)), &__tf_value, (uint)sizeof(__tf_value),     \
                       __LINE__);                                                            \
  })
#define read_channel_altera read_channel_intel
#define read_channel_nb_altera read_channel_nb_intel
#define write_channel_altera write_channel_intel
#define write_channel_nb_altera write_channel_nb_intel

/* Blocking, as the SDK's host pipes are in practice and as every threefold build treats them
 * (model/frontend/channel_lowering.cpp); they return 0, success. */
#define read_pipe(p, ptr)                                                                    \
  ({                                                                                         \
    __typeof__((void)0, *(ptr)) __tf_value;                                                  \
    __tf_ring_read(__tf_pipe_index(&(p), (uint)sizeof(p)), &__tf_value,                      \
                   (uint)sizeof(__tf_value), __LINE__);                                      \
    *(ptr) = __tf_value;                                                                     \
    0;                                                                                       \
  })
#define write_pipe(p, ptr)                                                                   \
  ({                                                                                         \
    __typeof__((void)0, *(ptr)) __tf_value = *(ptr);                                         \
    __tf_ring_write(__tf_pipe_index(&(p), (uint)sizeof(p)), &__tf_value,                     \
                    (uint)sizeof(__tf_value), __LINE__);                                     \
    0;                                                                                       \
  })

/* A single-work-item kernel with num_compute_units(X, Y, Z) is enqueued as X x Y x Z
 * work-groups of one work-item, so a compute unit's id is its work-group's. */
#define get_compute_id(dimension) ((uint)get_group_id(dimension))
