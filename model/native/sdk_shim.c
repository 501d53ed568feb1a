/* Linked into every native build of a user's kernel file (model/native/sdk_native_build.hpp):
 * the module's channel operations, work-item queries and barriers, forwarded to the runtime the
 * host binds at load time (the thread runtime for golden and ir, the cycle model for model).
 * Built with -fexceptions: a runtime ends a deadlocked kernel by throwing through these frames. */
static int (*tf_channel_fn)(int, void*, void*, int, int);
static unsigned long (*tf_work_item_fn)(int, unsigned);
static void (*tf_barrier_fn)(unsigned);

void tf_sdk_bind_runtime(int (*channel)(int, void*, void*, int, int),
                         unsigned long (*work_item)(int, unsigned), void (*barrier)(unsigned)) {
  tf_channel_fn = channel;
  tf_work_item_fn = work_item;
  tf_barrier_fn = barrier;
}

int tf_sdk_channel(int op, void* channel, void* value, int bytes, int site) {
  return tf_channel_fn(op, channel, value, bytes, site);
}

unsigned long tf_sdk_work_item(int query, unsigned dimension) {
  return tf_work_item_fn(query, dimension);
}

void tf_sdk_barrier(unsigned flags) { tf_barrier_fn(flags); }

/* Every load and store through a kernel's __global pointer parameter. */
static void (*tf_bounds_fn)(const void*, const void*, unsigned long, int);

void tf_sdk_bind_bounds_check(void (*check)(const void*, const void*, unsigned long, int)) {
  tf_bounds_fn = check;
}

void tf_sdk_bounds_check(const void* base, const void* address, unsigned long bytes, int site) {
  tf_bounds_fn(base, address, bytes, site);
}

/* Every integer division and remainder whose divisor is not a constant that cannot fault. */
static void (*tf_division_fn)(long, long, int, int, int);

void tf_sdk_bind_division_check(void (*check)(long, long, int, int, int)) {
  tf_division_fn = check;
}

void tf_sdk_division_check(long dividend, long divisor, int is_signed, int bits, int site) {
  tf_division_fn(dividend, divisor, is_signed, bits, site);
}

/* A kernel looping without channel operations: the cycle model advances time (and may end it). */
static void (*tf_yield_fn)(int);

void tf_model_bind_yield(void (*yield)(int)) { tf_yield_fn = yield; }

void tf_model_yield(int loop_site) { tf_yield_fn(loop_site); }
