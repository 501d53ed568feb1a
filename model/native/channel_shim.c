/* Linked into every natively compiled kernel module: the channel calls of the model branch of
 * kernels/hls/hls.h, forwarded to the runtime the host binds at load time. */
typedef int tf_int4 __attribute__((vector_size(16)));
struct tf_channel;

static tf_int4 (*tf_read)(struct tf_channel*);
static void (*tf_write)(struct tf_channel*, tf_int4);

void tf_model_bind_runtime(tf_int4 (*read)(struct tf_channel*),
                           void (*write)(struct tf_channel*, tf_int4)) {
  tf_read = read;
  tf_write = write;
}

tf_int4 tf_model_channel_read(struct tf_channel* channel) { return tf_read(channel); }

void tf_model_channel_write(struct tf_channel* channel, tf_int4 value) { tf_write(channel, value); }
