/* Linked into every natively compiled kernel module: the channel calls of the model branch of
 * kernels/hls/hls.h (and their timed forms, which carry a site number), forwarded to the runtime
 * the host binds at load time. Built with -fexceptions: a deadlocked kernel is ended by an
 * exception thrown through these frames. */
typedef int tf_int4 __attribute__((vector_size(16)));
struct tf_channel;

static tf_int4 (*tf_read)(struct tf_channel*, int);
static void (*tf_write)(struct tf_channel*, tf_int4, int);

void tf_model_bind_runtime(tf_int4 (*read)(struct tf_channel*, int),
                           void (*write)(struct tf_channel*, tf_int4, int)) {
  tf_read = read;
  tf_write = write;
}

tf_int4 tf_model_channel_read(struct tf_channel* channel) { return tf_read(channel, -1); }

void tf_model_channel_write(struct tf_channel* channel, tf_int4 value) {
  tf_write(channel, value, -1);
}

tf_int4 tf_model_channel_read_at(struct tf_channel* channel, int site) {
  return tf_read(channel, site);
}

void tf_model_channel_write_at(struct tf_channel* channel, tf_int4 value, int site) {
  tf_write(channel, value, site);
}

/* A kernel looping without channel operations: the cycle model advances time (and may end it). */
static void (*tf_yield_fn)(int);

void tf_model_bind_yield(void (*yield)(int)) { tf_yield_fn = yield; }

void tf_model_yield(int loop_site) { tf_yield_fn(loop_site); }
