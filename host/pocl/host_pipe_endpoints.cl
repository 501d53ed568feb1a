/* The host's ends of the hostpipes design's pipes on PoCL, which has no host pipes: a feeder
 * that streams the host's events into host_in and a drain that empties device_out until the end
 * packet. They run beside the kernel on their own queues, so the rings' bounded depth is real.
 * Only where the portability header emulates host pipes: an implementation with the SDK's own
 * (the threefold platform, a board) has its host pipe API instead. */
#if defined(THREEFOLD_TARGET_POCL)
__kernel void tf_host_pipe_feeder(__global const int4* restrict events, int count,
                                  HOST_PIPE_OUT(int4, pipe)) {
  for (int i = 0; i < count; i++) WRITE_HOST_PIPE(pipe, &events[i]);
}

__kernel void tf_host_pipe_drain(__global int4* restrict out, HOST_PIPE_IN(int4, pipe)) {
  int n = 0;
  int running = 1;
  while (running) {
    int4 value;
    READ_HOST_PIPE(pipe, &value);
    out[n++] = value;
    running = value.x != END_MARK;
  }
}
#endif
