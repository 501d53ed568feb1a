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
