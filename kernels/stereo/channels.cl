/* The seed's "channels" design (paper 4.5): combinedAggregator -> channel ca2p (int4) ->
 * combinedPixelProducer. Both kernels are invoked once per packet; the aggregator ends each
 * packet's stream with a (-1, -1, -1, -1) packet. The producer integrates levels (eq. 3) in its
 * own on-chip frames and writes level events (t, x | y << 16, level, camera), ended by -1. */
#include "hls/hls.h"
#include "stereo/stereo_config.h"
#include "stereo/deadline_scan.h"

#define FRAME_PIXELS (IMG_W * IMG_H)

CHANNEL(int4, ca2p, CA2P_DEPTH);

PERSISTENT_ARRAY(short, rpol, NUM_SCR * FRAME_PIXELS);
PERSISTENT_ARRAY(int, rtime, NUM_SCR * FRAME_PIXELS);
PERSISTENT_ARRAY(int, lastTs, NUM_SCR);
PERSISTENT_ARRAY(int, levels, NUM_SCR * FRAME_PIXELS);

void expireOlderThan(CHANNEL_ACCESS int scr, int thr, STATE_PTR short* rpol, STATE_PTR int* rtime) {
  const int base = scr * FRAME_PIXELS;
  for (int y = 0; y < IMG_H; y++) {
    /* Only a row with an expired pixel pays for the emission loop, one pixel per iteration. */
    if (!rowHasExpired(rtime, base + y * IMG_W, thr)) continue;
    for (int x = 0; x < IMG_W; x++) {
      const int i = base + y * IMG_W + x;
      if (rtime[i] < thr) {
        int4 tx = MAKE_INT4(rtime[i], PACK_XY(x, y), rpol[i], scr);
        WRITE_CHANNEL(ca2p, tx);
        rpol[i] = 0;
        rtime[i] = EMPTY_TIME;
      }
    }
  }
}

__kernel void combinedAggregator(CHANNEL_ACCESS __global const int* restrict buffer, int size,
                                 int aggregationTime, int initialize, int flush) {
  KERNEL_MEMORY(short, rpol, NUM_SCR * FRAME_PIXELS);
  KERNEL_MEMORY(int, rtime, NUM_SCR * FRAME_PIXELS);
  KERNEL_MEMORY(int, lastTs, NUM_SCR);
  if (initialize == 1) {
    for (int i = 0; i < NUM_SCR * FRAME_PIXELS; i++) {
      rpol[i] = 0;
      rtime[i] = EMPTY_TIME;
    }
    for (int i = 0; i < NUM_SCR; i++) lastTs[i] = 0;
  }
  for (int i = 0; i < size; i++) {
    const int ts = buffer[i * PACKED_EVENT_STRIDE + 0];
    const int xy = buffer[i * PACKED_EVENT_STRIDE + 1];
    const int pc = buffer[i * PACKED_EVENT_STRIDE + 2];
    const int scr = UNPACK_CAM(pc);
    followEpoch(scr, ts, lastTs[scr], rtime);
    lastTs[scr] = ts;
    expireOlderThan(WITH_CHANNELS scr, ts - aggregationTime, rpol, rtime);
    const int p = scr * FRAME_PIXELS + UNPACK_Y(xy) * IMG_W + UNPACK_X(xy);
    rpol[p] += UNPACK_P(pc);
    rtime[p] = ts;
  }
  /* End of stream: left camera first. A loop, not two calls: one scan in hardware, not two. */
  if (flush == 1) {
    for (int scr = CAMERA_LEFT; scr < NUM_SCR; scr++)
      expireOlderThan(WITH_CHANNELS scr, EMPTY_TIME, rpol, rtime);
  }
  int4 tx = MAKE_INT4(END_MARK, END_MARK, END_MARK, END_MARK);
  WRITE_CHANNEL(ca2p, tx);
}

__kernel void combinedPixelProducer(CHANNEL_ACCESS __global int* restrict out, int initialize) {
  KERNEL_MEMORY(int, levels, NUM_SCR * FRAME_PIXELS);
  if (initialize == 1) {
    for (int i = 0; i < NUM_SCR * FRAME_PIXELS; i++) levels[i] = 0;
  }
  int lpe = 0;
  int running = 1;
  while (running) {
    const int4 rx = READ_CHANNEL(ca2p);
    if (rx.x == END_MARK) {
      running = 0;
    } else {
      const int p = rx.w * FRAME_PIXELS + UNPACK_Y(rx.y) * IMG_W + UNPACK_X(rx.y);
      levels[p] += rx.z;
      out[lpe * AGG_STRIDE + 0] = rx.x;
      out[lpe * AGG_STRIDE + 1] = rx.y;
      out[lpe * AGG_STRIDE + 2] = levels[p];
      out[lpe * AGG_STRIDE + 3] = rx.w;
      lpe++;
    }
  }
  out[lpe * AGG_STRIDE + 0] = END_MARK;
}
